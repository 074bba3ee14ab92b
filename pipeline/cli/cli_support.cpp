#include "cli_support.h"

#include <unistd.h>

#include <charconv>
#include <csignal>
#include <cstdio>

#include "atomic_file.h"
#include "commands.h"

namespace bsc::cli {
namespace {

volatile std::sig_atomic_t interrupts = 0;

void on_interrupt(int) {
  interrupts = interrupts + 1;
  interrupt_token().cancel();
  if (interrupts >= 2) {
    remove_pending_temporary_files_from_signal_handler();
    _exit(130);
  }
}

}  // namespace

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 9);
  out.append(buffer, result.ptr);
}

CancelToken& interrupt_token() {
  static CancelToken token;
  return token;
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void add_max_vertices_option(CLI::App* command, long long& value) {
  command
      ->add_option("--max-vertices", value,
                   "Refuse meshes with more vertices than this (memory bound; default " +
                       std::to_string(kDefaultMaxVertices) + ", at most " +
                       std::to_string(kMaxFileVertices) + ")")
      ->check(CLI::Range(1LL, kMaxFileVertices));
}

ProgressLine::ProgressLine(bool enabled)
    : enabled_(enabled), tty_(isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::update(const StageProgress& p) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int percent = p.total > 0 ? 100 * p.done / p.total : 0;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s %d/%d (%d%%) %.1fs", p.stage.c_str(), p.done, p.total, percent,
                 seconds);
    std::fflush(stderr);
    dirty_ = true;
    return;
  }
  const int decile = percent / 10;
  if (p.stage == last_stage_ && decile == last_decile_ && p.done != p.total) return;
  last_stage_ = p.stage;
  last_decile_ = decile;
  std::fprintf(stderr, "%s %d/%d (%d%%) %.1fs\n", p.stage.c_str(), p.done, p.total, percent,
               seconds);
}

void ProgressLine::finish() {
  std::lock_guard lock(mutex_);
  if (dirty_) std::fputc('\n', stderr);
  dirty_ = false;
}

ProgressCallback ProgressLine::callback() {
  return [this](const StageProgress& p) { update(p); };
}

}  // namespace bsc::cli
