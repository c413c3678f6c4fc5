// What the autopilot backends share on their ground-station link (issue 13 item 3): a
// timeline command as GcsSession calls, and the session's counters for summary.json
// (link.gcs). The session itself is transport-free (autopilot/mavlink/gcs_session.h); each
// backend owns its socket (ArduPilot: TCP 5760 + 10 N; PX4: UDP 14540 + N).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "autopilot/mavlink/gcs_session.h"
#include "engine/config/config_node.h"
#include "engine/control/command.h"
#include "engine/core/geodetic.h"
#include "engine/estimation/estimate.h"

namespace quadsim {

/// Queues `command` on the session: arm, disarm, takeoff, land, mode, param, hold (where the
/// estimate is), goto (a reposition to the ENU position, its yaw as a heading). Returns ""
/// or, for a command the firmware cannot take (an unknown mode, sticks), why: the caller
/// makes it a command_refused event.
std::string queueCommand(mavlink::GcsSession& gcs, const Command& command, const Estimate& estimate,
                         const LocalEnuFrame& enu, const std::string& firmware_name);

/// A `params: {NAME: value, ...}` key of an autopilot controller: parameter names of at most
/// 16 characters (MAVLink's param_id), in file order. InputError at the node otherwise.
std::vector<std::pair<std::string, double>> parseParams(const ConfigNode& node, const std::string& firmware_name);

/// The metric commands_refused: those refused before reaching the session (`refused_here`)
/// and the session's refusals and timeouts (no session: only the first).
uint64_t commandsRefused(const mavlink::GcsSession* gcs, uint64_t refused_here);

/// The detail of the command_pending event at the end of a run: "the run ended before
/// FIRMWARE answered: arm, takeoff 5 m", or "" when nothing is pending. `not_ready` is added
/// when the session never became ready (what it waited for).
std::string pendingCommands(const mavlink::GcsSession& gcs, const std::string& firmware_name,
                            const std::string& not_ready);

/// The session's counters and last known state, `transport` naming the socket.
nlohmann::json gcsJson(const mavlink::GcsSession& gcs, const std::string& transport);

}  // namespace quadsim
