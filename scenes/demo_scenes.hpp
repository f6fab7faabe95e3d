// Sample scenes built from content Tessera generates itself (no third-party assets).
#pragma once
#include "scenes/scene.hpp"

#include <string>
#include <vector>

namespace tessera {

// The built-in demo: a 7x7 grid of textured PBR spheres (metallic across, roughness down) on a
// ground plane, two lights and ambient, tone mapped.
Scene demoSpheresScene(uint32_t segments = 48, uint32_t rings = 24);
Scene ssaoShowcaseScene();        // objects resting on a plane, ambient-lit: contact shadows
Scene reflectionsShowcaseScene(); // a glossy floor under objects, for SSR
Scene postShowcaseScene();        // HDR highlights: bloom, tone map, grade, FXAA

// Names of the built-in scenes ("demo", "ssao", "reflections", "post") and lookup by name.
const std::vector<std::string>& builtinSceneNames();
Scene builtinScene(const std::string& name); // throws std::invalid_argument for unknown names

// Procedural textures used by the demos (deterministic).
TextureData checkerAlbedo(uint32_t size, glm::vec3 a, glm::vec3 b, uint32_t checks);
TextureData bumpNormalMap(uint32_t size, uint32_t bumps, float strength);
TextureData flatNormalMap();
TextureData whiteTexture(bool srgb);

} // namespace tessera
