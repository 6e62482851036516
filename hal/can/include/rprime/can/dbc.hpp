// Renders the message set (message_set.hpp) as a DBC file, the CAN
// ecosystem's standard description. Host-only (std::string).
// hal/can/rprime.dbc is this function's output, checked in; regenerate it
// with `rprime-can-dbc hal/can/rprime.dbc` after changing the tables.
#pragma once

#include <string>

namespace rprime::can {

// Returns: the whole DBC text, deterministic (same tables, same bytes).
std::string render_dbc();

}  // namespace rprime::can
