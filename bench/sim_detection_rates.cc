// How often yolo-fastest-1.1-xl (default detector settings, each drone's camera and network
// input) detects each built-in scene object when at least half of it is visible and it is
// nearer than 4 m: frames every 0.25 s of each scene's flight, a detection of the object's
// class with IoU >= 0.3 against its visible box; and in the views it is not, what other class
// the detection that overlaps it most gives it.
#include <fmt/format.h>

#include <cstdio>
#include <map>
#include <opencv2/core/utility.hpp>

#include "core/coco_classes.h"
#include "core/settings.h"
#include "detect/detection_metrics.h"
#include "detect/yolo_detector.h"
#include "sim/distorted_camera.h"
#include "sim/image_effects.h"
#include "sim/object_visibility.h"
#include "sim/rasterizer.h"
#include "sim/scene_mesh.h"

namespace amaius {
namespace {

constexpr double kMinIoU = 0.3;

void Rates(const std::string& name, const std::string& drone) {
  const Scene scene = LoadScene(std::string(AMAIUS_SOURCE_DIR) + "/sim/scenes/" + name + ".yaml");
  const Mesh mesh = BuildSceneMesh(scene, ObjectPhotos(DataDir() / "detection"));
  const CameraProfile profile =
      LoadCameraProfile(ResolveCameraProfilePath(drone, DefaultConfigDir()));
  YoloDetector detector(FindModel("yolo-fastest-1.1-xl", ""),
                        YoloOptions::From(DetectorSettings{}, &profile));
  const DistortedCamera camera(profile);
  Rasterizer rasterizer(camera.canvas());
  ImageEffects effects({profile.width_px, profile.height_px}, {}, 1);
  const Flight flight(scene.flight, scene.wobble, 1);
  std::vector<int> seen(scene.objects.size(), 0), found(scene.objects.size(), 0);
  std::vector<std::map<std::string, int>> named_as(scene.objects.size());
  cv::Mat canvas, canvas_depth, bgr, depth;
  for (double t_s = 0; t_s < flight.duration_s(); t_s += 0.25) {
    const Eigen::Isometry3d pose = flight.At(t_s).world_from_body * profile.body_from_cam;
    rasterizer.Render(mesh, pose.inverse(), canvas, canvas_depth);
    camera.Distort(canvas, bgr);
    camera.DistortDepth(canvas_depth, depth);
    effects.Apply(t_s, {0, 0}, bgr);
    const auto detections = detector.Detect(bgr);
    for (const ObjectView& view : ViewObjects(scene, profile, pose, depth)) {
      if (view.visible_fraction < 0.5 || view.distance_m >= 4.0) continue;
      const auto i = static_cast<size_t>(view.object);
      const std::string& class_name = scene.objects[i].class_name;
      ++seen[i];
      // Named as its class, else the other class of the detection that overlaps it most.
      const Detection* other = nullptr;
      double other_iou = kMinIoU;
      bool named_right = false;
      for (const Detection& d : detections) {
        const double iou = IoU(d.box_px, view.box_px);
        named_right = named_right || (d.class_name == class_name && iou >= kMinIoU);
        if (d.class_name != class_name && iou >= other_iou) other = &d, other_iou = iou;
      }
      if (named_right)
        ++found[i];
      else if (other)
        ++named_as[i][other->class_name];
    }
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string rate = !CocoClassId(scene.objects[i].class_name) ? "- (not a COCO class)"
                             : seen[i] ? fmt::format("{:.2f}", static_cast<double>(found[i]) / seen[i])
                                       : "- (never near and half visible)";
    std::string others;
    for (const auto& [other, count] : named_as[i])
      others += fmt::format("  as {} {}", other, count);
    std::printf("%-6s %-16s object %zu %-14s in view %4d  detected %4d  rate %s%s\n", drone.c_str(),
                name.c_str(), i, scene.objects[i].class_name.c_str(), seen[i], found[i],
                rate.c_str(), others.c_str());
  }
}

}  // namespace
}  // namespace amaius

int main() {
  cv::setNumThreads(1);
  for (const char* drone : {"tello", "bebop2"}) {
    for (const char* scene : {"office_corridor", "lab_room", "narrow_passage"})
      amaius::Rates(scene, drone);
  }
  return 0;
}
