#include "detect/annotate.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

namespace amaius {

void DrawDetections(const std::vector<Detection>& detections, cv::Mat& bgr) {
  for (const Detection& d : detections) {
    // A stable colour per class.
    const cv::Scalar colour((d.class_id * 67) % 256, (d.class_id * 151 + 80) % 256,
                            (d.class_id * 29 + 160) % 256);
    const cv::Rect box(d.box_px);
    cv::rectangle(bgr, box, colour, 2);
    const std::string label = fmt::format("{} {:.2f}", d.class_name, d.confidence);
    int baseline = 0;
    const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
    const cv::Point origin(box.x, std::max(box.y, text.height + 4));
    cv::rectangle(bgr, cv::Rect(origin.x, origin.y - text.height - 4, text.width + 4, text.height + 4),
                  colour, cv::FILLED);
    cv::putText(bgr, label, origin + cv::Point(2, -3), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar::all(0), 1, cv::LINE_AA);
  }
}

}  // namespace amaius
