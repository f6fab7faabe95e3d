#include "scenes/scene.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace tessera {

glm::mat4 perspectiveZO(float yfov, float aspect, float znear, float zfar) {
  // Right-handed view space (camera looks down -Z), depth 0 at znear and 1 at zfar.
  return glm::perspectiveRH_ZO(yfov, aspect, znear, zfar);
}

glm::mat4 perspectiveInfiniteZO(float yfov, float aspect, float znear) {
  // The limit of perspectiveZO as zfar -> infinity: z_clip = -z_view - znear, w = -z_view, so
  // depth = 1 - znear / -z_view, reaching 1 only at infinity (glTF: zfar absent).
  float f = 1.0f / std::tan(yfov / 2.0f);
  glm::mat4 m(0.0f);
  m[0][0] = f / aspect;
  m[1][1] = f;
  m[2][2] = -1.0f;
  m[2][3] = -1.0f;
  m[3][2] = -znear;
  return m;
}

CameraData autoFrame(const Scene& scene, float aspect) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (auto& inst : scene.instances)
    for (auto& p : scene.meshes[inst.mesh].positions) {
      glm::vec3 w = glm::vec3(inst.transform * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  if (lo.x > hi.x) lo = glm::vec3(-1), hi = glm::vec3(1);
  glm::vec3 center = (lo + hi) * 0.5f;
  float radius = std::max(glm::length(hi - lo) * 0.5f, 1e-3f);
  CameraData c;
  c.yfov = 0.8f;
  float fit = std::min(c.yfov, 2.0f * std::atan(std::tan(c.yfov / 2) * aspect));
  float dist = radius / std::sin(fit / 2.0f);
  glm::vec3 eye = center + glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)) * dist;
  c.view = glm::lookAtRH(eye, center, glm::vec3(0, 1, 0));
  c.znear = std::max(dist - radius * 1.5f, dist * 0.01f);
  c.zfar = dist + radius * 1.5f;
  return c;
}

} // namespace tessera
