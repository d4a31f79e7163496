#include "kernel/types.hpp"

namespace icetraj::kernel {

std::string_view toString(Model m) {
  switch (m) {
    case Model::Dof3: return "3dof";
    case Model::Dof4: return "4dof";
    case Model::Dof6: return "6dof";
  }
  return "?";
}

std::string_view toString(AeroModel m) {
  switch (m) {
    case AeroModel::FlatPlateEmpirical: return "flat_plate_empirical";
    case AeroModel::Table: return "table";
    case AeroModel::Table6: return "table6";
    case AeroModel::FlatPlate6Dof: return "flat_plate_6dof";
    case AeroModel::SphereDrag: return "sphere_drag";
    case AeroModel::None: return "none";
  }
  return "?";
}

std::string_view toString(Status s) {
  switch (s) {
    case Status::Active: return "active";
    case Status::Crossed: return "crossed";
    case Status::Impact: return "impact";
    case Status::LeftDomain: return "left_domain";
    case Status::Timeout: return "timeout";
    case Status::Failed: return "failed";
  }
  return "?";
}

}  // namespace icetraj::kernel
