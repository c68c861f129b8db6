#include <gmsh.h>

#include <carbody/io/gmsh_session.hpp>

namespace carbody {

namespace {
std::mutex& gmsh_mutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

GmshSession::GmshSession() : m_lock(gmsh_mutex()) {
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

}  // namespace carbody
