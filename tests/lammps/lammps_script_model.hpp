// How LAMMPS reads an input script, as far as it decides what is a command: the
// tests of the LAMMPS writer (test_lammps.cpp) and its fuzzer (tests/fuzz) check
// with it that user text in a script never becomes, ends or joins a command.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace granular::testing {

// The commands LAMMPS 29Sep2021 reads from an input script (Input::file, then
// Input::parse): a line is read up to '\n' as a C string, so a NUL drops the rest
// of its line and the next line joins it; a line whose last printable character
// is '&', or that holds an odd number of """, goes on into the next one; then
// everything from a '#' outside quotes on is a comment.
inline std::vector<std::string> lammps_commands(const std::string& script) {
  std::vector<std::string> commands;
  std::string line;
  auto triples = [](const std::string& t) {
    int n = 0;
    for (std::size_t p = t.find("\"\"\""); p != std::string::npos; p = t.find("\"\"\"", p + 3)) ++n;
    return n;
  };
  auto finish = [&commands](const std::string& text) {
    std::string cmd;
    char quote = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if (quote == 0 && c == '#') break;
      if (text.compare(i, 3, "\"\"\"") == 0 && (quote == 0 || quote == 'T')) {
        quote = quote ? 0 : 'T';
        cmd += "\"\"\"";
        i += 2;
        continue;
      }
      if ((c == '"' || c == '\'') && (quote == 0 || quote == c)) quote = quote ? 0 : c;
      cmd += c;
    }
    const std::size_t b = cmd.find_first_not_of(" \t\r\n\f\v"), e = cmd.find_last_not_of(" \t\r\n\f\v");
    if (b != std::string::npos) commands.push_back(cmd.substr(b, e - b + 1));
  };
  std::istringstream in(script);
  for (std::string raw; std::getline(in, raw);) {
    if (const std::size_t nul = raw.find('\0'); nul != std::string::npos) {
      line += raw.substr(0, nul);  // fgets goes on reading over it
      continue;
    }
    line += raw;
    const std::size_t last = line.find_last_not_of(" \t\r\f\v");
    if (last != std::string::npos && line[last] == '&') {
      line.erase(last);
      continue;
    }
    if (triples(line) % 2) {
      line += '\n';
      continue;
    }
    finish(line);
    line.clear();
  }
  finish(line);
  return commands;
}

}  // namespace granular::testing
