#include "daemon/drone_links.h"

#include "daemon/cli_common.h"
#include "drivers/bebop/bebop_link.h"
#include "drivers/tello/tello_link.h"

namespace amaius {

void CheckDroneName(const std::string& drone) {
  if (drone != "tello" && drone != "bebop")
    throw UsageError("--drone: expected tello or bebop, got '" + drone + "'");
}

std::unique_ptr<DroneLink> MakeDroneLink(boost::asio::io_context& io, const std::string& drone,
                                         const Settings& settings) {
  CheckDroneName(drone);
  if (drone == "tello")
    return std::make_unique<TelloLink>(io, settings.tello, settings.link.flight_control);
  return std::make_unique<BebopLink>(io, settings.bebop, settings.link.flight_control);
}

std::string DroneCameraProfile(const std::string& drone) {
  return drone == "tello" ? "tello" : "bebop2";
}

std::string DroneAddress(const std::string& drone, const Settings& settings) {
  return drone == "tello" ? settings.tello.address : settings.bebop.address;
}

}  // namespace amaius
