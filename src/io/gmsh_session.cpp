#include <gmsh.h>

#include <carbody/io/gmsh_session.hpp>

namespace carbody {

namespace {
std::mutex& gmsh_mutex() {
  static std::mutex mutex;
  return mutex;
}
bool gmsh_initialised = false;  // guarded by gmsh_mutex()
}  // namespace

GmshSession::GmshSession() : m_lock(gmsh_mutex()) {
  if (gmsh_initialised) return;
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
  gmsh_initialised = true;
}

GmshSession::~GmshSession() {
  // Reverse order: an option set twice gets its value from before the first call.
  for (auto it = m_saved.rbegin(); it != m_saved.rend(); ++it) {
    try {
      gmsh::option::setNumber(it->first, it->second);
    } catch (...) {
    }
  }
  try {
    if (m_finalize) {
      gmsh::finalize();
      gmsh_initialised = false;
    } else {
      gmsh::clear();
    }
  } catch (...) {
  }
}

void GmshSession::set_number(const std::string& name, double value) {
  double earlier = 0.0;
  gmsh::option::getNumber(name, earlier);
  m_saved.emplace_back(name, earlier);
  gmsh::option::setNumber(name, value);
}

}  // namespace carbody
