// SPDX-License-Identifier: GPL-3.0-or-later
// The halo exchange a spatially decomposed interlock would do every step, measured between MPI
// ranks (docs/mpi_design.md): each rank gathers the state of its grains within the cutoff of the
// neighbouring domain (position, orientation, velocity, angular velocity, global id: 14 x 8 B)
// from its structure-of-arrays state, sends it to the neighbour and unpacks the neighbour's as
// ghosts; then the reverse pass returns the force and torque (6 x 8 B) computed on the ghosts and
// adds them to the owners, in ghost order (a fixed order: the sum is deterministic). This is the
// communication only; the pair work it enables is measured by `interlock bench settle`.
//
// usage: mpirun -n 2 build/studies/interlock-halo-bench [STEPS=2000] [GHOSTS ...]
// Prints one JSON line per ghost count: median and quartiles of the microseconds per exchange
// (forward + reverse) over STEPS exchanges, and the bytes moved per rank per step.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "shapes/types.hpp"
#include "shapes/util/rng.hpp"

using interlock::Quat;
using interlock::Vec3;

namespace {
constexpr int kForward = 14;  // doubles per ghost: x 3, q 4, v 3, w 3, id 1
constexpr int kReverse = 6;   // doubles per ghost: f 3, tau 3

struct Soa {
  std::vector<Vec3> x, v, w, f, tau;
  std::vector<Quat> q;
};
}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "interlock-halo-bench: run it on 2 ranks (mpirun -n 2), not %d\n", size);
    MPI_Finalize();
    return 2;
  }
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  std::vector<int> counts;
  for (int a = 2; a < argc; ++a) counts.push_back(std::atoi(argv[a]));
  if (counts.empty()) counts = {1000, 3500, 7000, 14000, 35000};
  const int peer = rank ^ 1;
  for (const int ng : counts) {
    // Owned grains: 10 per ghost (a domain ten cutoffs long), the ghosts a scattered subset of them
    // (gathered through an index list, as a real send list would be).
    const int n = 10 * ng;
    interlock::Rng rng(17 + rank);
    Soa s;
    for (int i = 0; i < n; ++i) {
      s.x.emplace_back(rng.uniform(), rng.uniform(), rng.uniform());
      s.v.emplace_back(rng.normal(), rng.normal(), rng.normal());
      s.w.emplace_back(rng.normal(), rng.normal(), rng.normal());
      s.q.push_back(Quat(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized());
      s.f.push_back(Vec3::Zero()), s.tau.push_back(Vec3::Zero());
    }
    std::vector<int> send_list(ng);
    for (int k = 0; k < ng; ++k) send_list[k] = static_cast<int>(rng.uniform() * n) % n;
    std::sort(send_list.begin(), send_list.end());
    std::vector<double> out(kForward * ng), in(kForward * ng), fout(kReverse * ng), fin(kReverse * ng);
    std::vector<Vec3> gx(ng), gv(ng), gw(ng);
    std::vector<Quat> gq(ng);
    std::vector<double> times;
    times.reserve(steps);
    for (int it = 0; it < steps + 50; ++it) {  // the first 50: warm-up, not timed
      MPI_Barrier(MPI_COMM_WORLD);
      const auto t0 = std::chrono::steady_clock::now();
      // forward: pack, exchange, unpack
      for (int k = 0; k < ng; ++k) {
        const int i = send_list[k];
        double* o = &out[kForward * k];
        o[0] = s.x[i].x(), o[1] = s.x[i].y(), o[2] = s.x[i].z();
        o[3] = s.q[i].w(), o[4] = s.q[i].x(), o[5] = s.q[i].y(), o[6] = s.q[i].z();
        o[7] = s.v[i].x(), o[8] = s.v[i].y(), o[9] = s.v[i].z();
        o[10] = s.w[i].x(), o[11] = s.w[i].y(), o[12] = s.w[i].z();
        o[13] = i;
      }
      MPI_Sendrecv(out.data(), kForward * ng, MPI_DOUBLE, peer, 1, in.data(), kForward * ng, MPI_DOUBLE, peer, 1,
                   MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      for (int k = 0; k < ng; ++k) {
        const double* g = &in[kForward * k];
        gx[k] = Vec3(g[0], g[1], g[2]), gq[k] = Quat(g[3], g[4], g[5], g[6]);
        gv[k] = Vec3(g[7], g[8], g[9]), gw[k] = Vec3(g[10], g[11], g[12]);
      }
      // reverse: the forces on the ghosts go back to their owners and are added in ghost order
      for (int k = 0; k < ng; ++k) {
        double* o = &fout[kReverse * k];
        o[0] = gv[k].x(), o[1] = gv[k].y(), o[2] = gv[k].z(), o[3] = gw[k].x(), o[4] = gw[k].y(), o[5] = gw[k].z();
      }
      MPI_Sendrecv(fout.data(), kReverse * ng, MPI_DOUBLE, peer, 2, fin.data(), kReverse * ng, MPI_DOUBLE, peer, 2,
                   MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      for (int k = 0; k < ng; ++k) {
        const int i = send_list[k];
        const double* g = &fin[kReverse * k];
        s.f[i] += Vec3(g[0], g[1], g[2]), s.tau[i] += Vec3(g[3], g[4], g[5]);
      }
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      if (it >= 50) times.push_back(us);
    }
    std::sort(times.begin(), times.end());
    auto q = [&](double p) { return times[static_cast<std::size_t>(p * (times.size() - 1))]; };
    double check = 0;  // keeps the unpacked ghosts and forces live
    for (int k = 0; k < ng; ++k) check += gx[k].x() + gq[k].w();
    for (int i = 0; i < n; ++i) check += s.f[i].x();
    if (rank == 0)
      std::printf(
          "{\"ghosts\": %d, \"steps\": %d, \"us_per_exchange_median\": %.2f, \"us_q25\": %.2f, \"us_q75\": %.2f, "
          "\"bytes_per_rank_per_step\": %d, \"check\": %.3g}\n",
          ng, steps, q(0.5), q(0.25), q(0.75), 8 * (kForward + kReverse) * ng, check);
  }
  MPI_Finalize();
  return 0;
}
