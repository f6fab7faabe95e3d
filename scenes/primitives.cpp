#include "scenes/primitives.hpp"

#include <cmath>
#include <numbers>

namespace tessera {

MeshData makeSphere(float radius, uint32_t segments, uint32_t rings) {
  MeshData m;
  m.name = "sphere";
  const float pi = std::numbers::pi_v<float>;
  for (uint32_t r = 0; r <= rings; ++r) {
    float v = float(r) / float(rings);
    float theta = v * pi;
    for (uint32_t s = 0; s <= segments; ++s) {
      float u = float(s) / float(segments);
      float phi = u * 2.0f * pi;
      glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                  -std::sin(theta) * std::sin(phi));
      m.positions.push_back(n * radius);
      m.normals.push_back(n);
      m.uvs.push_back({u, v});
      // d(position)/du direction: along increasing phi.
      m.tangents.push_back({-std::sin(phi), 0.0f, -std::cos(phi), 1.0f});
    }
  }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      // Counter-clockwise seen from outside (front faces under WebGPU's default 'ccw').
      if (r != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (r != rings - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  return m;
}

MeshData makePlane(float width, float depth, float uvScale) {
  MeshData m;
  m.name = "plane";
  float hw = width / 2, hd = depth / 2;
  glm::vec3 p[4] = {{-hw, 0, -hd}, {hw, 0, -hd}, {hw, 0, hd}, {-hw, 0, hd}};
  glm::vec2 uv[4] = {{0, 0}, {uvScale, 0}, {uvScale, uvScale}, {0, uvScale}};
  for (int i = 0; i < 4; ++i) {
    m.positions.push_back(p[i]);
    m.normals.push_back({0, 1, 0});
    m.uvs.push_back(uv[i]);
    m.tangents.push_back({1, 0, 0, 1});
  }
  m.indices = {0, 3, 2, 0, 2, 1}; // counter-clockwise seen from +Y
  return m;
}

MeshData makeCube(float size) {
  MeshData m;
  m.name = "cube";
  float h = size / 2;
  // Each face: normal, tangent (u direction), bitangent (v direction, down the texture).
  struct Face {
    glm::vec3 n, t, b;
  } faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
                {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
                {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}}};
  for (auto& f : faces) {
    uint32_t base = uint32_t(m.positions.size());
    glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (auto& uv : uvs) {
      glm::vec3 p = (f.n + f.t * (uv.x * 2 - 1) + f.b * (uv.y * 2 - 1)) * h;
      m.positions.push_back(p);
      m.normals.push_back(f.n);
      m.uvs.push_back(uv);
      // glTF handedness: cross(n, t) * w is tangent-space +Y, "up" in the image, i.e. -v.
      float w = glm::dot(glm::cross(f.n, f.t), f.b) > 0 ? -1.0f : 1.0f;
      m.tangents.push_back({f.t, w});
    }
    // Winding counter-clockwise seen from outside.
    bool flip = glm::dot(glm::cross(f.t, f.b), f.n) < 0;
    if (flip)
      m.indices.insert(m.indices.end(), {base, base + 3, base + 2, base, base + 2, base + 1});
    else
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

void generateNormals(MeshData& m) {
  m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    glm::vec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    m.normals[a] += n, m.normals[b] += n, m.normals[c] += n;
  }
  for (auto& n : m.normals) {
    float l = glm::length(n);
    n = l > 0 ? n / l : glm::vec3(0, 1, 0);
  }
}

void generateTangents(MeshData& m) {
  size_t n = m.positions.size();
  std::vector<glm::vec3> tan(n, glm::vec3(0.0f)), bit(n, glm::vec3(0.0f));
  if (m.uvs.size() != n) m.uvs.assign(n, glm::vec2(0.0f));
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    uint32_t a = m.indices[i], b = m.indices[i + 1], c = m.indices[i + 2];
    glm::vec3 e1 = m.positions[b] - m.positions[a], e2 = m.positions[c] - m.positions[a];
    glm::vec2 d1 = m.uvs[b] - m.uvs[a], d2 = m.uvs[c] - m.uvs[a];
    float det = d1.x * d2.y - d2.x * d1.y;
    if (std::fabs(det) < 1e-12f) continue; // degenerate UVs contribute nothing
    float r = 1.0f / det;
    glm::vec3 t = (e1 * d2.y - e2 * d1.y) * r, bt = (e2 * d1.x - e1 * d2.x) * r;
    for (uint32_t v : {a, b, c}) tan[v] += t, bit[v] += bt;
  }
  m.tangents.resize(n);
  for (size_t v = 0; v < n; ++v) {
    glm::vec3 nn = m.normals[v];
    glm::vec3 t = tan[v] - nn * glm::dot(nn, tan[v]);
    float l = glm::length(t);
    if (!(l > 1e-12f)) {
      // Any vector perpendicular to the normal.
      glm::vec3 ref = std::fabs(nn.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
      t = glm::normalize(glm::cross(ref, nn));
    } else {
      t /= l;
    }
    // glTF: cross(n, t) * w is tangent-space +Y, "up" in the image, which is -v.
    float w = glm::dot(glm::cross(nn, t), bit[v]) > 0.0f ? -1.0f : 1.0f;
    m.tangents[v] = glm::vec4(t, w);
  }
}

} // namespace tessera
