#include "core/calib/model_params.h"

#include <string>

#include "core/util/error.h"

namespace fslab::calib {

int numParams(ModelType type, int poly_terms) {
  switch (type) {
    case ModelType::kPolynomial:
      return 4 + poly_terms;
    case ModelType::kKannalaBrandt:
      return 8;
    case ModelType::kDoubleSphere:
    case ModelType::kEucm:
      return 6;
    case ModelType::kMei:
      return 9;
    case ModelType::kOcam:
      throw InputError("model ocam: imported from OCamCalib files only, not calibrated here");
    default:
      return 4;
  }
}

std::vector<double> paramsFromModel(const CameraModel& m) {
  std::vector<double> p = {m.fx, m.fy, m.cx, m.cy};
  switch (m.type) {
    case ModelType::kPolynomial:
    case ModelType::kKannalaBrandt:
      p.insert(p.end(), m.coeffs.begin(), m.coeffs.end());
      break;
    case ModelType::kDoubleSphere:
      p.push_back(m.xi), p.push_back(m.alpha);
      break;
    case ModelType::kEucm:
      p.push_back(m.alpha), p.push_back(m.beta);
      break;
    case ModelType::kMei:
      p.push_back(m.xi);
      p.insert(p.end(), m.coeffs.begin(), m.coeffs.end());
      break;
    case ModelType::kOcam:
      numParams(m.type);  // throws
      break;
    default:
      break;
  }
  return p;
}

CameraModel modelFromParams(ModelType type, const std::vector<double>& p) {
  CameraModel m;
  m.type = type;
  m.fx = p[0], m.fy = p[1], m.cx = p[2], m.cy = p[3];
  switch (type) {
    case ModelType::kPolynomial:
    case ModelType::kKannalaBrandt:
      m.coeffs.assign(p.begin() + 4, p.end());
      break;
    case ModelType::kDoubleSphere:
      m.xi = p[4], m.alpha = p[5];
      break;
    case ModelType::kEucm:
      m.alpha = p[4], m.beta = p[5];
      break;
    case ModelType::kMei:
      m.xi = p[4];
      m.coeffs.assign(p.begin() + 5, p.end());
      break;
    default:
      break;
  }
  return m;
}

std::vector<int> constantParams(ModelType type) {
  if (type == ModelType::kPolynomial) return {4};
  return {};
}

}  // namespace fslab::calib
