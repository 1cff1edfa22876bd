#include "blocks/ai/register.hpp"

#include "blocks/ai/causal_state.hpp"
#include "blocks/ai/df_da.hpp"
#include "blocks/ai/df_deta.hpp"
#include "blocks/ai/df_dmu_v.hpp"
#include "blocks/ai/df_dmu_x.hpp"
#include "blocks/ai/eps_v.hpp"
#include "blocks/ai/eps_x.hpp"
#include "blocks/ai/eps_y.hpp"
#include "blocks/ai/free_energy.hpp"
#include "blocks/ai/generalizer.hpp"
#include "blocks/ai/kinematic_map.hpp"
#include "blocks/ai/layer.hpp"

namespace aidrive {

void register_ai_blocks(Registry& registry) {
  registry.add(generalizer_doc(), make_factory<Generalizer>());
  registry.add(kinematic_map_doc(), make_factory<KinematicMap>());
  registry.add(eps_x_doc(), make_factory<EpsX>());
  registry.add(eps_y_doc(), make_factory<EpsY>());
  registry.add(eps_v_doc(), make_factory<EpsV>());
  registry.add(free_energy_doc(), make_factory<FreeEnergy>());
  registry.add(df_dmu_x_doc(), make_factory<DfDmuX>());
  registry.add(df_dmu_v_doc(), make_factory<DfDmuV>());
  registry.add(df_da_doc(), make_factory<DfDa>());
  registry.add(df_deta_doc(), make_factory<DfDeta>());
  registry.add(layer_doc(), make_factory<Layer>());
  registry.add(causal_state_doc(), make_factory<CausalState>());
}

}  // namespace aidrive
