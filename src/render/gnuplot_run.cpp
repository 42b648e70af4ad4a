// Running gnuplot on a script (plots.h, run_gnuplot): through gnuplot-iostream's pipe, with its messages in a
// temp file, SIGPIPE blocked while writing, and a failing exit status turned into an InputError.
#include <gnuplot-iostream.h>
#include <pthread.h>
#include <signal.h>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "io/atomic_file.h"
#include "render/plots.h"

namespace exo::render {
namespace {

/* Written into gnuplot's message file by the shell when gnuplot exits with a non-zero status. */
constexpr const char* kExitMarker = "[exo-render] gnuplot exited with status";

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string run_gnuplot(const std::string& script, const std::string& work_dir, const std::string& gnuplot) {
  /* Look the program up first: writing into the pipe of a shell that found nothing would raise
   * SIGPIPE. */
  if (io::find_program(gnuplot).empty())
    throw InputError("gnuplot",
                     "cannot find the program \"" + gnuplot + "\" (install gnuplot-nox)");
  /* gnuplot's messages go to a hidden temp file in work_dir (never committed) instead of our stderr. */
  io::TempFile err((std::filesystem::path(work_dir) / "exo-gnuplot-stderr").string());
  /* A gnuplot that dies early must not kill us with SIGPIPE: block it in this thread while writing,
     then drop a pending one. The thread's signal mask is restored afterwards. */
  sigset_t pipe_signal, old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  {
    /* The shell records a failing exit status in the message file, so pclose itself always succeeds
       (and gnuplot-iostream has nothing to print). */
    const std::string err_file = shell_quote(err.temp());
    Gnuplot gp(shell_quote(gnuplot) + " 2>" + err_file + " || echo \"" + std::string(kExitMarker) +
               " $?\" >>" + err_file);
    gp << script << "exit\n";
  }  // ~Gnuplot flushes and pcloses: gnuplot has finished and closed its outputs here
  const timespec no_wait{0, 0};
  while (sigtimedwait(&pipe_signal, nullptr, &no_wait) > 0) {
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  const std::string messages =
      io::file_exists(err.temp()) ? io::read_file(err.temp()) : std::string();
  if (messages.find(kExitMarker) != std::string::npos) throw InputError("gnuplot", messages);
  return messages;
}

}  // namespace exo::render
