#pragma once
// Stopping safely: the signal handlers every command of korevo-robot that
// moves or serves installs (run, calibrate, hil), the flag they set, which
// the interpreter polls between matrix operations, and a frame's time budget
// (HIL) that sets the same flag.
#include <csignal>

namespace korevo::robot {

// The flag the signal handlers set; run_robot installs them, and every
// command that moves or serves installs them with install_stop_handlers():
// SIGINT, SIGTERM, SIGHUP, SIGQUIT and SIGTSTP set the flag (and interrupt
// blocking calls); SIGPIPE is ignored; a fatal signal stops the motors armed
// with arm_fatal_motor_stop (bus -1: none) with raw ioctls, then kills.
bool stop_requested();
int stop_signal();  // the signal that asked to stop (0: none yet)
void request_stop(int signal);
// For Interpreter::set_interrupt: set by a stop signal and by an expired
// frame budget. start_frame_budget arms SIGALRM after `ms` (the handlers
// must be installed) and clears an old expiry; end_frame_budget disarms it
// and says whether it expired.
const volatile std::sig_atomic_t* interrupt_flag();
void start_frame_budget(int ms);
bool end_frame_budget();
void install_stop_handlers();
void arm_fatal_motor_stop(int bus_fd, int left_address, int right_address);

}  // namespace korevo::robot
