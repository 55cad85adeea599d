#include "korevo/eval/eval_session.hpp"

#include <algorithm>
#include <memory>

#include "korevo/files/core_files.hpp"
#include "korevo/files/file_read.hpp"
#include "korevo/config/provenance.hpp"
#include "korevo/core/eval_report.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"

namespace korevo::eval {

namespace {
// A program list's size: ten thousand programs of the deepest kind fit many times.
constexpr std::size_t kMaxProgramListBytes = std::size_t{64} << 20;
}  // namespace

bool run_eval(const config::RobotSetup& setup, const EvalRequest& req, std::FILE* out, Error& err) {
  if (req.frames.empty() || req.frames.size() != req.frame_names.size()) {
    err = Error{"", 0, 0, "no image to evaluate on"};
    return false;
  }
  auto interp = std::make_unique<Interpreter>(setup.profile);
  auto program = std::make_unique<Program>();
  auto set_frame = [&](std::size_t k) {
    const GrayImage& g = req.frames[k];
    if (interp->set_image(g.pixels.data(), g.width, g.height, g.width)) return true;
    err = Error{req.frame_names[k], 0, 0,
                "image " + std::to_string(g.width) + "x" + std::to_string(g.height) + " exceeds the interpreter's " +
                    std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight)};
    return false;
  };

  if (!req.program_path.empty()) {
    Error le;
    std::string text;
    if (!files::load_program_file(req.program_path, *program, le, &text)) {
      err = le;
      return false;
    }
    // An evolved program says what it was evolved with; warn when this differs.
    for (const std::string& w :
         config::provenance_warnings(config::read_provenance(text), setup.robot_path, setup.profile_path))
      std::fprintf(stderr, "%s\n", w.c_str());
    if (!set_frame(0)) return false;
    const EvalResult r = interp->run(*program);
    const DriveCommand c = drive_command(r.omega, r.v, setup.robot.drive_limits());
    std::fputs(format_eval_report(r, c, interp->image_cycles(), setup.profile).c_str(), out);
    if (!r.ok) {
      err = Error{"", 0, 0, "evaluation failed"};
      return false;
    }
    return true;
  }

  std::string text;
  if (!files::read_file_bounded(req.list_path, kMaxProgramListBytes, "a program list", text, err)) return false;
  int index = 0, line_no = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line(text.data() + at, end - at);
    at = end + 1;
    ++line_no;
    if (is_list_filler(line)) continue;
    Error le;
    if (!parse_expression(line, *program, le, req.list_path)) {
      le.line = line_no;
      le.column = std::max(le.column, 1);  // a whole-line problem points at its start
      err = le;
      return false;
    }
    interp->reset_state();  // each program's frames in order, from zero registers
    for (std::size_t k = 0; k < req.frames.size(); ++k) {
      if (!set_frame(k)) return false;
      std::fputs(format_eval_line(index, static_cast<int>(k), interp->run(*program)).c_str(), out);
    }
    ++index;
  }
  return true;
}

}  // namespace korevo::eval
