// The exit codes of `granular` (the table is in main.cpp; this is the text that
// `granular run --help` prints and the numbers the commands return).
#pragma once

namespace granular::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;
inline constexpr int kExitNoGraphics = 7;  // no display, no OSMesa / OpenGL 3.3, no ffmpeg for --mp4
inline constexpr int kExitInterruptedSetup = 8;  // before the first step: nothing to save
inline constexpr int kExitInterrupted = 130;
// 2 to 6 are granular::ErrorKind's values (error.hpp): Error::exit_code().

inline constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0    success\n"
    "  1    usage error (unknown option, missing argument, an output that is an input or another output)\n"
    "  2    invalid scene (unknown key, wrong type, value out of range, impossible geometry)\n"
    "  3    unreadable or corrupt input file (scene, initial configuration CSV, checkpoint)\n"
    "  4    an output file cannot be written (--out, --dump, --checkpoint; not a regular file; a full disk)\n"
    "  5    the run diverged (NaN, runaway energy, a grain through a wall)\n"
    "  6    a relaxation did not reach rest within protocol.max_relax_steps\n"
    "  7    no display (gui), no OSMesa / OpenGL 3.3 or no ffmpeg for --mp4 (render)\n"
    "  8    interrupted while the scene was being set up (placing grains): nothing had run, nothing to save\n"
    "  130  interrupted by Ctrl-C (SIGINT) or SIGTERM; a checkpoint was written\n";

}  // namespace granular::app
