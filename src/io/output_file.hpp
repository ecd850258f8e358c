// src/io/output_file.hpp - an output written whole or not at all (docs/cli.md,
// "An output file is written whole or not at all").
//
// A regular file (or a name that does not exist yet) is written into a
// temporary file beside it and renamed into place by commit(): an existing
// file keeps its mode and, where the process may set it, its owner and group;
// a symbolic link is followed (the file it names is replaced, the link stays).
// Anything else - a character device (/dev/null, /dev/full), a FIFO, a pipe
// given as /dev/fd/N (`-o >(cmd)`), and "-" (standard output) - is never
// replaced: it is opened and written in place at commit() from a spool, a
// temporary file without a name (in TMPDIR, or /tmp), so that it too gets all
// or nothing - unless the output is made `live`: then such an output is
// opened at once and written as the rows come (flush() passes them on; a
// live feed's reader sees each row when it is complete), while a regular
// file is still written whole or not at all. Every write, the flush and the
// close are checked: a failure is a DataError naming the output and the
// system's reason.
//
// An output made with an OutputScope (one, the plumb tool's, in main) is
// held by it: commit() does all of that but the rename, and the renames wait
// for OutputScope::publish(), the program's last step once standard output
// has been written and checked: a command that fails at any point, its
// standard output included, replaces nothing. An output made without one is
// renamed by commit() itself.
//
// A temporary file with a name is listed in its output's scope, from its
// creation to its rename; OutputScope::remove_on_signals() makes SIGINT,
// SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ remove them before the signal ends
// the program as it would have (the exit status still says which signal).
// From the start of publish() these signals no longer end it.
#pragma once

#include <signal.h>

#include <atomic>
#include <climits>
#include <cstddef>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace plumb {

/// A stream buffer over a file descriptor it owns: write(2) in blocks,
/// retried on EINTR; the first failure's errno is kept (std::filebuf loses it,
/// and the message of a full disk must say so).
class FdBuffer final : public std::streambuf {
 public:
  explicit FdBuffer(int fd);
  FdBuffer(const FdBuffer&) = delete;
  FdBuffer& operator=(const FdBuffer&) = delete;
  ~FdBuffer() override;  ///< closes the descriptor (unchecked: close() checks)
  int fd() const noexcept { return fd_; }
  /// Writes what is buffered; false on failure (error() says why).
  bool flush_all();
  /// flush_all(), then close(2); false when either failed.
  bool close();
  /// errno of the first failure, 0 when none.
  int error() const noexcept { return error_; }

 protected:
  int_type overflow(int_type c) override;
  int sync() override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  bool write_out(const char* data, std::size_t size);
  int fd_;
  int error_ = 0;
  std::unique_ptr<char[]> buf_;
};

class OutputScope;

/// An output that is written whole or not at all (see above).
class AtomicOutput {
 public:
  /// `path` "-" means standard output. Opening a file output creates the
  /// temporary file next to `path`; failure (no such directory, no
  /// permission, a directory given, an empty name) is a DataError.
  explicit AtomicOutput(std::string path);
  /// The same, the output held by `scope` (see above), which outlives it.
  /// `live`: an output that is not a regular file (standard output, a pipe,
  /// a FIFO, a device) is written as it goes, not spooled.
  AtomicOutput(std::string path, OutputScope& scope, bool live = false);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput();  ///< removes the temporary file unless committed

  std::ostream& stream() noexcept { return *out_; }
  const std::string& path() const noexcept { return path_; }
  /// The temporary file's path (empty for standard output, a device or a
  /// pipe, and once committed).
  const std::string& temp_path() const noexcept { return temp_path_; }
  /// Flushes and renames the temporary file into place (or writes the spool
  /// to standard output, the device or the pipe). DataError on a failure;
  /// the previous content of a regular file is then untouched. For an output
  /// of an OutputScope not yet published, the file is flushed, closed and
  /// checked now and renamed by OutputScope::publish().
  void commit();
  /// commit(), the rename done now even for an output of an OutputScope: for
  /// a file read again before the command ends (plumb demo's steps read the
  /// files the earlier steps made).
  void commit_now();
  /// DataError "write error: REASON" (the system's reason of the first
  /// failed write) when a write to stream() has failed; nothing otherwise.
  /// For a writer that checks the stream as it goes.
  void check_writes() const;
  /// True when the output is written as it goes (a live output that is
  /// not a regular file).
  bool streamed() const noexcept { return streamed_; }
  /// A streamed output: what stream() holds, written out now (and checked:
  /// DataError as check_writes()). Nothing for any other.
  void flush();

 private:
  AtomicOutput(std::string path, OutputScope* scope, bool live);
  void discard() noexcept;
  void finish(bool hold);
  std::string path_;
  std::string final_path_;  ///< path_ with a symbolic link followed
  std::string temp_path_;
  OutputScope* scope_ = nullptr;  ///< the scope that lists it and holds its rename; none: renamed at commit()
  int slot_ = -1;                 ///< the temporary file's place in the scope's list of live temporary files
  std::unique_ptr<FdBuffer> buf_;
  std::unique_ptr<std::ostream> out_;
  bool spooled_ = false;   ///< standard output, a device or a pipe: the spool is written there at commit()
  bool streamed_ = false;  ///< standard output, a device or a pipe, live: written in place as it goes
  bool committed_ = false;
};

/// The outputs of a program's command (see above): the list of their live
/// temporary files, which a signal removes, and their renames, held back to
/// the end. One, in main, made before any output is opened and given to
/// every output; used from the thread that made it (a signal handler reads
/// the list from any thread).
class OutputScope {
 public:
  OutputScope();
  OutputScope(const OutputScope&) = delete;
  OutputScope& operator=(const OutputScope&) = delete;
  /// Removes the temporary files of the outputs not published, then gives
  /// the signals of remove_on_signals() their previous handlers back.
  ~OutputScope();
  /// Installs the handler of SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ (a
  /// file larger than `ulimit -f`) that removes every live temporary file of
  /// this scope's outputs, then ends the program by the same signal at its
  /// default action. A signal that is ignored (as nohup ignores SIGHUP) stays
  /// ignored. Once per program (std::logic_error for a second scope while
  /// one has them), before any output is opened.
  void remove_on_signals();
  /// Renames every held output into place, in the order they were committed:
  /// the program's last step; an output committed after it is renamed at
  /// once. It first blocks the signals of remove_on_signals() for good (one
  /// that arrives from then on is never delivered: the program ends by its
  /// exit status, which says what became of the outputs); a handler already
  /// running on another thread ends the program first. DataError when a
  /// rename fails: the outputs renamed before it stay in place, the others
  /// are removed.
  void publish();
  /// The signal handler's work (src/io/output_file.cpp); async-signal-safe.
  static void remove_live_temps_and_reraise(int sig);
  /// Lists `path`, a temporary file of an output, as live: a slot, or -1
  /// when it cannot be listed (too long, every slot taken): its output still
  /// removes it, only a signal would not.
  int list(const std::string& path) noexcept;
  /// The slot of list() free again (-1: none).
  void unlist(int slot) noexcept;

 private:
  friend class AtomicOutput;  // holds its rename in held_

  /// A slot the signal handler reads without allocating or locking: 0
  /// (free), 1 (being written) or 2 (live: `path` is a temporary file to
  /// remove). Slots are taken round-robin, so a slot is written again only
  /// after every other one was: a handler running on another thread never
  /// reads a path while it is rewritten in practice (plumb has one or two
  /// outputs open at a time).
  struct Slot {
    std::atomic<int> state{0};
    char path[PATH_MAX] = {};
  };
  static constexpr std::size_t max_live = 64;
  /// A finished temporary file waiting for its rename.
  struct Held {
    std::string path, final_path, temp_path;
    int slot;
  };
  std::unique_ptr<Slot[]> slots_;  ///< max_live slots, on the heap: main runs in a small stack
  std::atomic<std::size_t> next_slot_{0};
  std::atomic_flag cleaning_ = ATOMIC_FLAG_INIT;  ///< taken by the first signal's handler, or by publish()
  std::vector<Held> held_;
  bool published_ = false;
  bool handlers_installed_ = false;
  struct sigaction old_actions_[5] = {};  ///< the handlers remove_on_signals() replaced, one per signal
  bool replaced_[5] = {};
};

/// A spool: a temporary file without a name in TMPDIR (or /tmp), open for
/// reading and writing; nothing is left behind however the program ends (a
/// file system without O_TMPFILE: a named file, listed in `scope` if given,
/// removed at once). DataError naming `for_path` when it cannot be made.
int make_spool(const std::string& for_path, OutputScope* scope = nullptr);

/// Standard output, checked: while it lives, std::cout writes through an
/// FdBuffer on descriptor 1 (every write(2) checked, the reason of a failure
/// kept). finish() at the end of a command writes what is left and closes
/// the descriptor; DataError("-", "write error on standard output: REASON")
/// when any write to it failed. One, in main.
class StandardOutput {
 public:
  StandardOutput();
  StandardOutput(const StandardOutput&) = delete;
  StandardOutput& operator=(const StandardOutput&) = delete;
  ~StandardOutput();  ///< writes what is left (unchecked) and gives std::cout its buffer back
  void finish();

 private:
  FdBuffer buf_;
  std::streambuf* old_;
};

}  // namespace plumb
