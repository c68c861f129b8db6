#pragma once
/// The Gmsh SDK keeps global state: one session at a time in the process. A GmshSession holds the
/// process-wide Gmsh lock for its lifetime and leaves Gmsh as the next session expects it: no
/// model (gmsh::clear) and every option it set through set_number back at its value from before,
/// also when an exception leaves the scope. Every use of the gmsh:: API (reader, generators) runs
/// inside one and sets options only through set_number.
///
/// Gmsh is initialised by the first session (quiet: no terminal output, verbosity 1, errors only)
/// and stays initialised for the next ones, finalised only after a session that ran a script
/// (finalize_at_end: a .geo may set any option, and no API lists them to restore): libgmsh 4.8
/// does not free what initialize
/// allocates, so a finalize/initialize pair per session grows the process without bound — on the
/// 4-element fuzz/seeds/msh/beam.msh, 46 → 115 MB RSS over 2,500 reads, faster as it goes; the
/// YAML fuzz target reached libFuzzer's 2 GB limit after 74,606 reads (validation/README.md,
/// hostile inputs). A CLI run reads one or two meshes; a Python session or a fuzzer reads many.
/// A script meshes for far longer than its finalize/initialize pair costs.
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace carbody {

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

  /// gmsh::option::setNumber(name, value), restored to its earlier value when the session ends.
  void set_number(const std::string& name, double value);
  /// Ends the session with gmsh::finalize (the next one initialises again): after a script.
  void finalize_at_end() { m_finalize = true; }

 private:
  std::unique_lock<std::mutex> m_lock;
  std::vector<std::pair<std::string, double>> m_saved;  ///< options set, earlier values
  bool m_finalize = false;
};

}  // namespace carbody
