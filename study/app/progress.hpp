// The session app's progress lines on the experimenter's terminal
// ("heritage session: trial glazing 1 started"); tests that drive the
// window wait for them, so every part of the app writes them one way.
#pragma once

#include <ostream>
#include <string>

namespace heritage::study::app {

class Progress {
 public:
  explicit Progress(std::ostream& out) : out_(out) {}
  void say(const std::string& line) const { out_ << "heritage session: " << line << std::endl; }

 private:
  std::ostream& out_;
};

}  // namespace heritage::study::app
