// subdivide(): several refinement steps of any polygon mesh (imports: n-gons, open boundaries,
// non-manifold edges) on flat halfedge-style arrays, as the live surface refines the cube shell
// (the rule of Dupuy and Vanhoey, HPG 2021). Only level 0's edges are searched for (around each
// vertex); every later level's vertices, edges and corners follow from their parents' by arithmetic:
//   - vertices of level k + 1: [vertex points | edge points | face points], by parent index;
//   - corner c's child quad is face c of level k + 1: corners 4c .. 4c + 3 = (V'_c, E_c, F, E_prev(c));
//   - edges of level k + 1: [the two halves of each parent edge e (2e from its first vertex,
//     2e + 1 from its second) | one inner edge per parent corner c (from E_c to F)].
// Points are sums scattered over corners and edges in index order with the rules and arithmetic
// of refine() (the one-step reference): face and edge points equal its to the bit, vertex
// points add their edge midpoints in another order (a few ulps). The vertex numbering differs
// from refine()'s (its edges are numbered by a sort); faces, corners and face data do not.
#include <array>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "core/subdiv/refine.h"
#include "core/subdiv/rules.h"

namespace bl {

namespace {

// One level's topology and points. Level 0 reads the input mesh and its BaseEdges in place.
struct LevelView {
  const uint32_t* faceStart = nullptr;   // level 0 only; above it face f is the quad of corners [4f, 4f + 4)
  const uint32_t* cornerFace = nullptr;  // level 0 only
  const uint32_t* cornerVert = nullptr;
  const uint32_t* cornerEdge = nullptr;
  const std::array<uint32_t, 2>* edgeVerts = nullptr;
  const uint8_t* edgeFaces = nullptr;  // faces along each edge (3 means three or more)
  const uint8_t* onBase = nullptr;     // per corner, as PolyMesh::cornerOnBaseEdge
  const glm::dvec3* pos = nullptr;
  size_t vertices = 0, edges = 0, faces = 0, corners = 0;
  const glm::vec2* tile = nullptr;  // per corner, PolyMesh::cornerTile (null: none)

  uint32_t faceOf(uint32_t c) const { return faceStart ? cornerFace[c] : c >> 2; }
  uint32_t next(uint32_t c) const {
    if (!faceStart) return (c & ~3u) | ((c + 1) & 3u);
    const uint32_t f = cornerFace[c];
    return c + 1 == faceStart[f + 1] ? faceStart[f] : c + 1;
  }
  uint32_t prev(uint32_t c) const {
    if (!faceStart) return (c & ~3u) | ((c + 3) & 3u);
    const uint32_t f = cornerFace[c];
    return c == faceStart[f] ? faceStart[f + 1] - 1 : c - 1;
  }
};

// A level made by a step (every face a quad).
struct Level {
  std::vector<uint32_t> cornerVert, cornerEdge;
  std::vector<std::array<uint32_t, 2>> edgeVerts;
  std::vector<uint8_t> edgeFaces, onBase;
  std::vector<glm::dvec3> pos;
  std::vector<glm::vec2> tile;

  LevelView view() const {
    LevelView v{nullptr, nullptr, cornerVert.data(), cornerEdge.data(), edgeVerts.data(), edgeFaces.data(), onBase.data(),
                pos.data(), pos.size(), edgeVerts.size(), cornerVert.size() / 4, cornerVert.size()};
    v.tile = tile.empty() ? nullptr : tile.data();
    return v;
  }
};

// What one face contributes at a step (refine()'s FaceRule and VertexWeights). Faces of the same
// shape share one entry: the faces refer to it by index.
struct FaceWeights {
  FaceRule rule;
  VertexWeights vertex;
  bool smooth = true;
};
struct WeightTable {
  std::vector<FaceWeights> entries;
  std::vector<uint32_t> ofBaseFace;

  WeightTable(const PolyMesh& m, int step) {
    std::map<std::tuple<bool, float, float, float>, uint32_t> shared;
    ofBaseFace.resize(m.faceCount());
    for (size_t f = 0; f < m.faceCount(); ++f) {
      const FaceData& d = m.faces[f];
      FaceWeights w;
      w.rule = faceRule(d, step);
      w.vertex = vertexWeights(w.rule.vertex);
      w.smooth = d.smooth;
      if (w.rule.useCentre) {  // its own centre: its own entry
        ofBaseFace[f] = uint32_t(entries.size());
        entries.push_back(w);
        continue;
      }
      auto [it, fresh] = shared.emplace(std::make_tuple(d.smooth, d.factors.face, d.factors.edge, d.factors.vertex), uint32_t(entries.size()));
      if (fresh) entries.push_back(w);
      ofBaseFace[f] = it->second;
    }
  }
};

// Level 0's edges: corners along the same pair of vertices (either way round) share one, numbered
// in order of their first corner. Found around each vertex (its outgoing corners): no sort.
struct BaseEdges {
  std::vector<uint32_t> cornerFace, cornerEdge;
  std::vector<std::array<uint32_t, 2>> edgeVerts;
  std::vector<uint8_t> edgeFaces;

  explicit BaseEdges(const PolyMesh& m) {
    const size_t nc = m.corners.size(), nv = m.vertexCount();
    cornerFace.resize(nc);
    for (uint32_t f = 0; f < m.faceCount(); ++f)
      for (uint32_t c = m.faceStart[f]; c < m.faceStart[f + 1]; ++c) cornerFace[c] = f;
    auto next = [&](uint32_t c) { return c + 1 == m.faceStart[cornerFace[c] + 1] ? m.faceStart[cornerFace[c]] : c + 1; };
    std::vector<uint32_t> start(nv + 1, 0), out(nc);  // the corners leaving each vertex, ascending
    for (uint32_t v : m.corners) ++start[v + 1];
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    {
      std::vector<uint32_t> fill(start.begin(), start.end() - 1);
      for (uint32_t c = 0; c < nc; ++c) out[fill[m.corners[c]]++] = c;
    }
    cornerEdge.resize(nc);
    edgeVerts.reserve(nc / 2 + 1);
    edgeFaces.reserve(nc / 2 + 1);
    for (uint32_t c = 0; c < nc; ++c) {
      const uint32_t a = m.corners[c], b = m.corners[next(c)];
      uint32_t first = c;  // the first corner along a - b, either way
      for (uint32_t i = start[a]; i < start[a + 1] && out[i] < first; ++i)
        if (m.corners[next(out[i])] == b) first = out[i];
      for (uint32_t i = start[b]; i < start[b + 1] && out[i] < first; ++i)
        if (m.corners[next(out[i])] == a) first = out[i];
      if (first == c) {
        cornerEdge[c] = uint32_t(edgeVerts.size());
        edgeVerts.push_back({a, b});
        edgeFaces.push_back(1);
      } else {
        const uint32_t e = cornerEdge[c] = cornerEdge[first];
        edgeFaces[e] = uint8_t(std::min(edgeFaces[e] + 1, 3));
      }
    }
  }
};

// Per vertex, the sums of a step's vertex rule besides F (summed in the vertex point's own slot).
struct VertexSums {
  glm::dvec3 R{0.0};  // the edge midpoints, or at a boundary vertex its boundary neighbours
  double wF = 0, wCC = 0, wV = 0;
  uint32_t corners = 0, edges = 0;
  bool boundary = false, allSmooth = true;
};

// One step: the child of `p`. weightOf[faceWeight[f]] are the weights of p's face f. With
// `last`, only what a PolyMesh keeps is made (no edges).
Level refineLevel(const LevelView& p, const FaceWeights* weightOf, const uint32_t* faceWeight, bool last,
                  std::vector<VertexSums>& sums) {
  const size_t nv = p.vertices, ne = p.edges, nf = p.faces, nc = p.corners;
  Level child;
  child.pos.assign(nv + ne + nf, glm::dvec3(0.0));
  glm::dvec3* vertexPoint = child.pos.data();
  glm::dvec3* edgePoint = vertexPoint + nv;
  glm::dvec3* facePoint = edgePoint + ne;
  auto weights = [&](uint32_t f) -> const FaceWeights& { return weightOf[faceWeight[f]]; };

  // Face points (4.13).
  for (size_t f = 0; f < nf; ++f) {
    glm::dvec3 c;
    if (!p.faceStart) {
      const uint32_t* v = p.cornerVert + 4 * f;
      c = (p.pos[v[0]] + p.pos[v[1]] + p.pos[v[2]] + p.pos[v[3]]) / 4.0;
    } else {
      c = glm::dvec3(0.0);
      const uint32_t n = p.faceStart[f + 1] - p.faceStart[f];
      for (uint32_t i = p.faceStart[f]; i < p.faceStart[f + 1]; ++i) c += p.pos[p.cornerVert[i]];
      if (n) c /= double(n);
    }
    const FaceRule& r = weights(uint32_t(f)).rule;
    facePoint[f] = r.useCentre ? r.face * c + (1.0 - r.face) * r.centre : c;
  }

  // Edge points (4.11, 6.1): the faces' points and edge factors summed over the edge's corners;
  // boundary and non-manifold edges keep their midpoint.
  {
    std::vector<double> edgeFactor(ne, 0.0);
    for (uint32_t c = 0; c < nc; ++c) {
      const uint32_t e = p.cornerEdge[c], f = p.faceOf(c);
      edgePoint[e] += facePoint[f];
      edgeFactor[e] += weights(f).rule.edge;
    }
    for (uint32_t e = 0; e < ne; ++e) {
      const glm::dvec3 mid = 0.5 * (p.pos[p.edgeVerts[e][0]] + p.pos[p.edgeVerts[e][1]]);
      if (p.edgeFaces[e] != 2) {
        edgePoint[e] = mid;
        continue;
      }
      const double fE = 0.5 * edgeFactor[e];
      edgePoint[e] = fE * mid + (1.0 - fE) * (0.5 * edgePoint[e]);
    }
  }

  // Vertex points: the mean over the faces around V of each face's point on F -> CC -> V.
  sums.assign(nv, VertexSums());
  for (uint32_t c = 0; c < nc; ++c) {
    const uint32_t v = p.cornerVert[c], f = p.faceOf(c);
    VertexSums& s = sums[v];
    const FaceWeights& w = weights(f);
    vertexPoint[v] += facePoint[f];
    s.wF += w.vertex.F;
    s.wCC += w.vertex.CC;
    s.wV += w.vertex.V;
    ++s.corners;
    s.allSmooth &= w.smooth;
  }
  bool anyBoundary = false;
  for (uint32_t e = 0; e < ne; ++e) {
    const auto [a, b] = p.edgeVerts[e];
    const glm::dvec3 mid = 0.5 * (p.pos[a] + p.pos[b]);
    sums[a].R += mid;
    sums[b].R += mid;
    ++sums[a].edges;
    ++sums[b].edges;
    if (p.edgeFaces[e] != 2) anyBoundary = sums[a].boundary = sums[b].boundary = true;
  }
  if (anyBoundary) {  // open meshes (imports only): R and edges become the boundary neighbours
    for (VertexSums& s : sums)
      if (s.boundary) {
        s.R = glm::dvec3(0.0);
        s.edges = 0;
      }
    for (uint32_t e = 0; e < ne; ++e) {
      if (p.edgeFaces[e] != 1) continue;
      const auto [a, b] = p.edgeVerts[e];
      sums[a].R += p.pos[b];
      sums[b].R += p.pos[a];
      ++sums[a].edges;
      ++sums[b].edges;
    }
  }
  for (uint32_t v = 0; v < nv; ++v) {
    const VertexSums& s = sums[v];
    const glm::dvec3& V = p.pos[v];
    if (s.corners == 0) {
      vertexPoint[v] = V;  // isolated vertex
    } else if (s.boundary) {
      vertexPoint[v] = (s.allSmooth && s.edges == 2) ? (6.0 * V + s.R) / 8.0 : V;
    } else {
      const double n = double(s.edges);
      const glm::dvec3 F = vertexPoint[v] / double(s.corners), R = s.R / n;
      const glm::dvec3 CC = (F + 2.0 * R + (n - 3.0) * V) / n;
      vertexPoint[v] = (1.0 / double(s.corners)) * (s.wF * F + s.wCC * CC + s.wV * V);
    }
  }

  // The children's topology.
  child.cornerVert.resize(4 * nc);
  child.onBase.resize(4 * nc);
  const uint32_t edgeBase = uint32_t(nv), faceBase = uint32_t(nv + ne);
  for (uint32_t c = 0; c < nc; ++c) {
    const uint32_t pc = p.prev(c);
    uint32_t* v = &child.cornerVert[4 * c];
    v[0] = p.cornerVert[c];
    v[1] = edgeBase + p.cornerEdge[c];
    v[2] = faceBase + p.faceOf(c);
    v[3] = edgeBase + p.cornerEdge[pc];
    uint8_t* b = &child.onBase[4 * c];
    b[0] = p.onBase[c];
    b[1] = b[2] = 0;
    b[3] = p.onBase[pc];
  }
  if (p.tile) {
    // Tile coordinates, face-varying and linear (OpenSubdiv's "linear all"): a tile never
    // smooths across its face's border.
    child.tile.resize(4 * nc);
    glm::vec2 centre(0.0f);
    uint32_t centreOf = UINT32_MAX;
    for (uint32_t c = 0; c < nc; ++c) {
      const uint32_t f = p.faceOf(c);
      if (f != centreOf) {
        centre = glm::vec2(0.0f);
        uint32_t n = 0;
        for (uint32_t k = c;; k = p.next(k)) {
          centre += p.tile[k];
          ++n;
          if (p.next(k) == c) break;
        }
        centre /= float(n);
        centreOf = f;
      }
      glm::vec2* t = &child.tile[4 * c];
      t[0] = p.tile[c];
      t[1] = 0.5f * (p.tile[c] + p.tile[p.next(c)]);
      t[2] = centre;
      t[3] = 0.5f * (p.tile[p.prev(c)] + p.tile[c]);
    }
  }
  if (last) return child;
  child.cornerEdge.resize(4 * nc);
  child.edgeVerts.resize(2 * ne + nc);
  child.edgeFaces.resize(2 * ne + nc);
  for (uint32_t e = 0; e < ne; ++e) {
    for (uint32_t i = 0; i < 2; ++i) {
      child.edgeVerts[2 * e + i] = {p.edgeVerts[e][i], edgeBase + e};
      child.edgeFaces[2 * e + i] = p.edgeFaces[e];
    }
  }
  const uint32_t innerBase = uint32_t(2 * ne);
  for (uint32_t c = 0; c < nc; ++c) {
    const uint32_t pc = p.prev(c), e = p.cornerEdge[c], ep = p.cornerEdge[pc], v = p.cornerVert[c];
    uint32_t* ce = &child.cornerEdge[4 * c];
    ce[0] = 2 * e + (p.edgeVerts[e][0] == v ? 0 : 1);
    ce[1] = innerBase + c;
    ce[2] = innerBase + pc;
    ce[3] = 2 * ep + (p.edgeVerts[ep][0] == v ? 0 : 1);
    child.edgeVerts[innerBase + c] = {edgeBase + e, faceBase + p.faceOf(c)};
    child.edgeFaces[innerBase + c] = 2;
  }
  return child;
}

}  // namespace

PolyMesh subdivide(const PolyMesh& mesh, int levels) {
  if (levels <= 0) return mesh;
  const BaseEdges t(mesh);
  LevelView zero{mesh.faceStart.data(), t.cornerFace.data(), mesh.corners.data(), t.cornerEdge.data(),
                 t.edgeVerts.data(), t.edgeFaces.data(), mesh.cornerOnBaseEdge.data(), mesh.positions.data(),
                 mesh.vertexCount(), t.edgeVerts.size(), mesh.faceCount(), mesh.corners.size()};
  zero.tile = mesh.cornerTile.empty() ? nullptr : mesh.cornerTile.data();
  std::vector<VertexSums> sums;
  const WeightTable first(mesh, 1);
  Level level = refineLevel(zero, first.entries.data(), first.ofBaseFace.data(), levels == 1, sums);
  if (levels > 1) {
    // Every step after the first has the same rules (faceRule(), step >= 2), by level-1 face
    // (= level-0 corner): a level-k face f descends from level-1 face f >> 2 (k - 1).
    const WeightTable later(mesh, 2);
    std::vector<uint32_t> weightOfFace(mesh.corners.size());
    for (uint32_t c = 0; c < mesh.corners.size(); ++c) weightOfFace[c] = later.ofBaseFace[t.cornerFace[c]];
    for (int k = 1; k < levels; ++k) {
      if (k > 1) {  // this level's faces, each its ancestor's entry
        std::vector<uint32_t> next(level.cornerVert.size() / 4);
        for (size_t f = 0; f < next.size(); ++f) next[f] = weightOfFace[f >> 2];
        weightOfFace.swap(next);
      }
      level = refineLevel(level.view(), later.entries.data(), weightOfFace.data(), k + 1 == levels, sums);
    }
  }
  PolyMesh out;
  out.positions = std::move(level.pos);
  out.corners = std::move(level.cornerVert);
  out.cornerOnBaseEdge = std::move(level.onBase);
  out.cornerTile = std::move(level.tile);
  const size_t faces = out.corners.size() / 4;
  out.faceStart.resize(faces + 1);
  for (size_t f = 0; f <= faces; ++f) out.faceStart[f] = uint32_t(4 * f);
  // Face f of level L descends from level-1 face f >> 2 (L - 1), the child of level-0 corner f >> 2 (L - 1).
  // Copied in, not assigned over a default-made array: the biggest array here, written once.
  const int shift = 2 * (levels - 1);
  out.faces.reserve(faces);
  for (size_t f = 0; f < faces; ++f) out.faces.push_back(mesh.faces[t.cornerFace[f >> shift]]);
  return out;
}

}  // namespace bl
