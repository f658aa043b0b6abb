// The drones amaius speaks to, by name: their links and what goes with them.
#pragma once

#include <memory>
#include <string>

#include "core/settings.h"
#include "drivers/asio.h"
#include "drivers/drone_link.h"

namespace amaius {

// tello or bebop; throws UsageError for another name.
void CheckDroneName(const std::string& drone);
std::unique_ptr<DroneLink> MakeDroneLink(boost::asio::io_context& io, const std::string& drone,
                                         const Settings& settings);
std::string DroneCameraProfile(const std::string& drone);
std::string DroneAddress(const std::string& drone, const Settings& settings);

}  // namespace amaius
