#pragma once
// The one exception type the library throws. Messages name the parameter or file that was wrong,
// the value, and what would be right: "camera.fov_deg: 0 is outside [0.1, 179] degrees". The
// renderer names its own fields ("camera.z", "scene.fog_distance"); the server and the CLI map
// those to their parameter names (the table of voxel/render/params.hpp).
#include <stdexcept>
#include <string>

namespace voxel {

class Error : public std::runtime_error {
 public:
  // `subject` is the parameter name or file path the error is about (may be empty).
  Error(std::string subject, const std::string& message)
      : std::runtime_error(subject.empty() ? message : subject + ": " + message),
        subject_(std::move(subject)),
        message_(message) {}
  const std::string& subject() const { return subject_; }
  const std::string& message() const { return message_; }  // what() without "subject: "

 private:
  std::string subject_, message_;
};

}  // namespace voxel
