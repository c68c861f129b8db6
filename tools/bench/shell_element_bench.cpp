// Element cost per cell of the shell kernels (shell_mitc4, shell_tri3), consistent and lumped
// mass, 200,000 calls each on a slightly warped 0.2 m quad / triangle (steel, 3 mm).
// Not a CMake target; from the repository root, build it with the four element sources
// src/elements/{shell_mitc4,shell_tri3,shell_drilling,rigid_offset}.cpp:
//   g++ -O3 -DNDEBUG -std=c++17 -I/usr/include/eigen3 -Iinclude <this file> <those four> -o bench
// (for a before/after comparison, build the same file against `git archive <commit> include src`).
#include <carbody/elements/shell_mitc4.hpp>
#include <carbody/elements/shell_tri3.hpp>
#include <chrono>
#include <cstdio>
using namespace carbody;
int main() {
  ShellSection s{{2.1e11, 0.3, 7850}, 0.003, 0.0};
  std::array<Vec3, 4> q = {Vec3(0, 0, 0), Vec3(0.2, 0.01, 0.002), Vec3(0.21, 0.19, -0.001),
                           Vec3(-0.01, 0.2, 0.001)};
  std::array<Vec3, 3> t = {Vec3(0, 0, 0), Vec3(0.2, 0.01, 0.002), Vec3(0.05, 0.19, -0.001)};
  const int n = 200000;
  double sink = 0;
  for (int scheme = 0; scheme < 2; ++scheme) {
    MassScheme m = scheme ? MassScheme::Lumped : MassScheme::Consistent;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      q[0].x() = 1e-9 * i;
      sink += shell_mitc4(q, s, m).M(2, 2);
    }
    auto t1 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      t[0].x() = 1e-9 * i;
      sink += shell_tri3(t, s, m).M(2, 2);
    }
    auto t2 = std::chrono::steady_clock::now();
    std::printf("%s: quad %.3f us/cell, tri %.3f us/cell\n", scheme ? "lumped" : "consistent",
                std::chrono::duration<double, std::micro>(t1 - t0).count() / n,
                std::chrono::duration<double, std::micro>(t2 - t1).count() / n);
  }
  std::printf("%g\n", sink);
}
