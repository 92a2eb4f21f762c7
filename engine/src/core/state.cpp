#include "granular/state.hpp"

namespace granular {

void State::resize(int n) {
  for (Eigen::ArrayXd* a : {&x, &y, &vx, &vy, &fx, &fy, &radius, &mass, &inv_mass})
    a->setZero(n);
  kind.assign(static_cast<std::size_t>(n), GrainKind::Free);
}

}  // namespace granular
