#pragma once
/// The Gmsh SDK keeps global state: one session at a time in the process. A GmshSession holds the
/// process-wide Gmsh lock for its lifetime, initialises Gmsh quietly (no terminal output,
/// verbosity 1: errors only) and always finalises it, also when an exception leaves the scope.
/// Every use of the gmsh:: API (reader, generators) runs inside one.
#include <mutex>

namespace carbody {

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::unique_lock<std::mutex> m_lock;
};

}  // namespace carbody
