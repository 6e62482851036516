// agent::step_as<telemetry::counters> (agent_step.hpp), in its own
// translation unit so that it compiles as the only step of the unit.
#include "agent_step.hpp"

namespace rprime::core {

template action agent::step_as<telemetry::counters>(step_kind, std::uint16_t, q16, bool, action);

}  // namespace rprime::core
