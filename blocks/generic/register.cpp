#include "blocks/generic/register.hpp"

#include "blocks/generic/clock.hpp"
#include "blocks/generic/constant.hpp"
#include "blocks/generic/expression.hpp"
#include "blocks/generic/gain.hpp"
#include "blocks/generic/integrator.hpp"
#include "blocks/generic/mux.hpp"
#include "blocks/generic/samples.hpp"
#include "blocks/generic/saturation.hpp"
#include "blocks/generic/selector.hpp"
#include "blocks/generic/sine.hpp"
#include "blocks/generic/state_space.hpp"
#include "blocks/generic/step.hpp"
#include "blocks/generic/sum.hpp"
#include "blocks/generic/unit_delay.hpp"
#include "blocks/generic/zoh.hpp"

namespace aidrive {

namespace {
template <class B>
void add(Registry& registry) {
  registry.add(B::doc(), make_factory<B>());
}
}  // namespace

void register_generic_blocks(Registry& registry) {
  // Sources
  add<Constant>(registry);
  add<Clock>(registry);
  add<Step>(registry);
  add<Sine>(registry);
  add<Samples>(registry);
  // Math
  add<Gain>(registry);
  add<Sum>(registry);
  add<Saturation>(registry);
  add<Selector>(registry);
  add<Mux>(registry);
  // Dynamics
  add<Integrator>(registry);
  add<Zoh>(registry);
  add<UnitDelay>(registry);
  add<StateSpace>(registry);
  add<Expression>(registry);
}

}  // namespace aidrive
