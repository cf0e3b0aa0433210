#pragma once
// Failpoints: crashes and I/O errors injected at the crash-consistency points of durable
// writes, for the fault tests (docs/RELIABILITY.md). Compiled in; without the variable each
// point costs one test of a flag.
//
//   GAITEVO_FAILPOINT=NAME[:N][,NAME[:N]...]     NAME = SITE.ACTION, SITE = FILE.STEP
//
// FILE: the kind of file written (failpoint_file_kind): checkpoint, stats, champion, best,
// report, timing, run, cache, genome, other, or `any`. STEP: write (the temporary file's
// data), fsync (the temporary file), rename (over the target), dirsync (the folder).
// ACTION: kill (SIGKILL right after the step succeeded), fail (the step fails with EIO),
// short (write only: half the data is written, then ENOSPC), pause (2 s after the step).
// Sites outside file writes: result.send.nan (a worker's trial result gets a NaN fitness).
// N: the N-th time the site is reached fires (default 1), once.
#include <string>
#include <string_view>

namespace gaitevo {

enum class FailAction { None, Kill, Fail, Short, Pause, Nan };

// What GAITEVO_FAILPOINT asks of this visit of FILE.STEP (counted); None when unset.
FailAction failpoint(std::string_view file, std::string_view step);
// Carries out the after-step actions: kill ends the process, pause sleeps 2 s.
void failpoint_after(FailAction action);
// The FILE of a path: checkpoint (*.ckpt), stats (stats.csv), timing (timing.csv), champion
// (champion.genome), best (best/*.genome), genome (other *.genome), run (run.toml), report
// (*.html), cache (*.robustness.json), other.
std::string_view failpoint_file_kind(std::string_view path);
// Re-reads GAITEVO_FAILPOINT and resets the counts (tests).
void reload_failpoints();

}  // namespace gaitevo
