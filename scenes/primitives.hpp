// Procedural meshes: UV sphere, plane, cube, all with normals, UVs and tangents.
#pragma once
#include "scenes/scene.hpp"

namespace tessera {

MeshData makeSphere(float radius, uint32_t segments, uint32_t rings);
MeshData makePlane(float width, float depth, float uvScale = 1.0f);
MeshData makeCube(float size);
// Per-vertex tangents from UV gradients (Lengyel's method), orthogonalised against the normal;
// handedness in w. Degenerate UVs give a tangent perpendicular to the normal.
void generateTangents(MeshData& mesh);
// Smooth per-vertex normals from the triangles (area weighted) when a mesh has none.
void generateNormals(MeshData& mesh);

} // namespace tessera
