#include "stop_signals.hpp"

#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <csignal>

#include "korevo/hal/koremotor.hpp"

namespace korevo::robot {
namespace {

// What a signal handler may write: the XScale (ARMv5) has no atomic
// instructions, so the flag is the standard volatile sig_atomic_t.
volatile std::sig_atomic_t g_signal = 0;
// The interpreter's interrupt flag (a stop, or the frame budget's alarm) and
// whether the budget was what set it.
volatile std::sig_atomic_t g_interrupt = 0;
volatile std::sig_atomic_t g_budget_expired = 0;

void on_signal(int s) {
  g_signal = s;
  g_interrupt = 1;
}
void on_alarm(int) {
  g_budget_expired = 1;
  g_interrupt = 1;
}

// For a fatal signal: the bus and the addresses, set once the motors are
// open, so that the handler can stop the wheels with raw ioctls before the
// process dies.
volatile int g_bus_fd = -1;
int g_left_address = 0, g_right_address = 0;

void on_fatal_signal(int s) {
  hal::stop_motors_raw(g_bus_fd, g_left_address, g_right_address);
  std::signal(s, SIG_DFL);
  std::raise(s);
}

}  // namespace

void install_stop_handlers() {
  g_signal = 0;
  g_interrupt = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction alarm {};
  alarm.sa_handler = on_alarm;
  sigemptyset(&alarm.sa_mask);
  sigaction(SIGALRM, &alarm, nullptr);
  // Ending the run: a terminal closed (SIGHUP, an ssh or WiFi drop), a stop
  // key (SIGTSTP would freeze the watchdog with the wheels turning).
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGTSTP}) sigaction(s, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);  // a closed log pipe is not a reason to die
  struct sigaction fatal {};
  fatal.sa_handler = on_fatal_signal;
  sigemptyset(&fatal.sa_mask);
  fatal.sa_flags = SA_RESETHAND;
  for (const int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(s, &fatal, nullptr);
}

void arm_fatal_motor_stop(int bus_fd, int left_address, int right_address) {
  g_left_address = left_address;
  g_right_address = right_address;
  g_bus_fd = bus_fd;
}

bool stop_requested() { return g_signal != 0; }
int stop_signal() { return g_signal; }
void request_stop(int signal) {
  g_signal = signal;
  g_interrupt = 1;
}
const volatile std::sig_atomic_t* interrupt_flag() { return &g_interrupt; }

namespace {
timer_t g_budget_timer{};
bool g_budget_armed = false;
}  // namespace

void start_frame_budget(int ms) {
  g_budget_expired = 0;
  g_interrupt = 0;
  if (g_signal != 0) g_interrupt = 1;  // a stop that came just before
  // SIGALRM to this thread only (the evaluating one), so that no other
  // thread's blocking call is interrupted by it.
  sigevent ev{};
  ev.sigev_notify = SIGEV_THREAD_ID;
  ev.sigev_signo = SIGALRM;
  ev._sigev_un._tid = static_cast<pid_t>(syscall(SYS_gettid));  // sigev_notify_thread_id
  g_budget_armed = timer_create(CLOCK_MONOTONIC, &ev, &g_budget_timer) == 0;
  if (!g_budget_armed) return;
  itimerspec t{};
  t.it_value.tv_sec = ms / 1000;
  t.it_value.tv_nsec = static_cast<long>(ms % 1000) * 1'000'000;
  timer_settime(g_budget_timer, 0, &t, nullptr);
}

bool end_frame_budget() {
  if (g_budget_armed) timer_delete(g_budget_timer);
  g_budget_armed = false;
  return g_budget_expired != 0;
}

}  // namespace korevo::robot
