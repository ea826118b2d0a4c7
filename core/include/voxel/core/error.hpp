#pragma once
// The one exception type the library throws. Messages name the parameter or file that was wrong,
// the value, and what would be right: "camera.fov: 0 is outside (0, 180) degrees".
#include <stdexcept>
#include <string>

namespace voxel {

class Error : public std::runtime_error {
 public:
  // `subject` is the parameter name or file path the error is about (may be empty).
  Error(std::string subject, const std::string& message)
      : std::runtime_error(subject.empty() ? message : subject + ": " + message),
        subject_(std::move(subject)) {}
  const std::string& subject() const { return subject_; }

 private:
  std::string subject_;
};

}  // namespace voxel
