#include "core/subdiv/rules.h"

#include <algorithm>

namespace bl {

FaceRule faceRule(const FaceData& face, int step) {
  FaceRule r;
  if (!face.smooth) return r;  // block rule
  double fF = std::clamp(double(face.factors.face), 0.0, 1.0);
  double fE = std::clamp(double(face.factors.edge), 0.0, 1.0);
  double fV = std::clamp(double(face.factors.vertex), 0.0, 1.0);
  // Stored as float: snap the sphere's 1/3 so that it is exact.
  if (std::abs(fV - 1.0 / 3.0) < 1e-6) fV = 1.0 / 3.0;
  if (step <= 1) {
    r.face = fF;
    r.edge = fE;
    r.vertex = fV;
    r.useCentre = face.hasCube && fF < 1.0;
    r.centre = glm::dvec3(face.cubeCentre);
  } else {
    r.face = 1.0;
    r.edge = fE >= 0.5 ? fE : 1.0 - fE;
    r.vertex = fV >= 1.0 / 3.0 ? fV : 1.0 - 2.0 * fV;
  }
  return r;
}

VertexWeights vertexWeights(double fV) {
  VertexWeights w;
  if (fV >= 1.0 / 3.0) {
    double t = (fV - 1.0 / 3.0) * 1.5;  // 0 at 1/3, 1 at 1
    w.F = 0.0;
    w.CC = 1.0 - t;
    w.V = t;
  } else {
    double t = fV * 3.0;  // 0 at 0, 1 at 1/3
    w.F = 1.0 - t;
    w.CC = t;
    w.V = 0.0;
  }
  return w;
}

}  // namespace bl
