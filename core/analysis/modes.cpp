#include "core/analysis/modes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/analysis/assignment.hpp"

namespace rotorhq {
namespace {

constexpr std::array<std::string_view, kNumRotorGroups> kRotorGroupNames = {
    "flap collective", "flap regressive", "flap progressive", "flap differential",
    "lag collective",  "lag regressive",  "lag progressive",  "lag differential"};

constexpr std::array<std::string_view, kNumModeBlocks> kBlockNames = {
    "body",       "flap collective",  "flap cyclic",       "flap differential", "lag collective",
    "lag cyclic", "lag differential", "inflow collective", "inflow cyclic",     "FCS"};

// The two inflow blocks compete with the rotor groups for modes (rows 8 and 9 of the score matrix).
constexpr int kInflowCyclicRow = kNumRotorGroups;
constexpr int kInflowCollectiveRow = kNumRotorGroups + 1;
constexpr int kNumScoreRows = kNumRotorGroups + 2;

ModeBlock BlockOfGroup(RotorGroup g) {
  switch (g) {
    case RotorGroup::kFlapCollective:
      return ModeBlock::kFlapCollective;
    case RotorGroup::kFlapRegressive:
    case RotorGroup::kFlapProgressive:
      return ModeBlock::kFlapCyclic;
    case RotorGroup::kFlapDifferential:
      return ModeBlock::kFlapDifferential;
    case RotorGroup::kLagCollective:
      return ModeBlock::kLagCollective;
    case RotorGroup::kLagRegressive:
    case RotorGroup::kLagProgressive:
      return ModeBlock::kLagCyclic;
    case RotorGroup::kLagDifferential:
      return ModeBlock::kLagDifferential;
  }
  return ModeBlock::kBody;
}

bool IsFlap(RotorGroup g) {
  return static_cast<int>(g) < static_cast<int>(RotorGroup::kLagCollective);
}

std::string RigidBodyName(int state, bool oscillatory) {
  switch (state) {
    case kU:
      return oscillatory ? "longitudinal oscillation" : "surge (u)";
    case kV:
      return oscillatory ? "lateral oscillation" : "sway (v)";
    case kW:
      return "heave";
    case kP:
    case kPhi:
      return oscillatory ? "roll oscillation" : "roll";
    case kQ:
    case kTheta:
      return oscillatory ? "pitch oscillation" : "pitch";
    case kR:
    case kPsi:
      return oscillatory ? "yaw oscillation" : "yaw";
    default:
      return "rigid body";
  }
}

// Eigen-decomposition of one diagonal block of A, with left eigenvectors.
struct BlockModes {
  std::vector<int> rows;  // model indices of the block's states
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd V, W;  // right eigenvectors (columns), left eigenvectors (rows of W), W V = I
  std::vector<bool> reliable;
};

bool Decompose(const Eigen::MatrixXd& A, BlockModes& b) {
  const auto n = static_cast<Eigen::Index>(b.rows.size());
  Eigen::MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j)
      a(i, j) = A(b.rows[static_cast<std::size_t>(i)], b.rows[static_cast<std::size_t>(j)]);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
  if (es.info() != Eigen::Success) return false;
  b.lambda = es.eigenvalues();
  b.V = es.eigenvectors();
  // Left eigenvectors as the rows of the pseudo-inverse of V: where V is singular (a defective
  // eigenvalue, e.g. a Jordan block) the rows of the other modes are still exact duals, whereas an
  // LU inverse would spread infinities into every mode.
  b.W = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd>(b.V).pseudoInverse();
  const Eigen::MatrixXcd wv = b.W * b.V;
  b.reliable.assign(static_cast<std::size_t>(n), true);
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXcd e = Eigen::VectorXcd::Zero(n);
    e[k] = 1.0;
    const double dual_error = (wv.row(k).transpose() - e).norm();
    const double kappa = b.W.row(k).norm() * b.V.col(k).norm();
    b.reliable[static_cast<std::size_t>(k)] =
        std::isfinite(dual_error) && dual_error < 1e-6 && kappa < 1e8;
  }
  return true;
}

double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const double na = a.squaredNorm(), nb = b.squaredNorm();
  if (!(na > 0.0 && nb > 0.0)) return 0.0;
  return std::norm(a.dot(b)) / (na * nb);
}

// Share of a rotor group's block in a mode, zero when the cyclic whirl is on the other group's
// side.
double GroupShare(const Mode& m, RotorGroup g, double omega_rad_s) {
  const double share = m.block_participation[static_cast<std::size_t>(BlockOfGroup(g))];
  const double whirl = IsFlap(g) ? m.flap_whirl_rad_s : m.lag_whirl_rad_s;
  switch (g) {
    case RotorGroup::kFlapRegressive:
    case RotorGroup::kLagRegressive:
      return whirl <= omega_rad_s ? share : 0.0;
    case RotorGroup::kFlapProgressive:
    case RotorGroup::kLagProgressive:
      return whirl > omega_rad_s ? share : 0.0;
    default:
      return share;
  }
}

std::string Percent(double x) { return fmt::format("{:.0f} %", 100.0 * x); }

}  // namespace

std::string_view RotorGroupName(RotorGroup group) {
  return kRotorGroupNames[static_cast<std::size_t>(group)];
}

const std::array<RotorGroup, kNumRotorGroups>& AllRotorGroups() {
  static const std::array<RotorGroup, kNumRotorGroups> all = {
      RotorGroup::kFlapCollective,   RotorGroup::kFlapRegressive, RotorGroup::kFlapProgressive,
      RotorGroup::kFlapDifferential, RotorGroup::kLagCollective,  RotorGroup::kLagRegressive,
      RotorGroup::kLagProgressive,   RotorGroup::kLagDifferential};
  return all;
}

std::string_view ModeBlockName(ModeBlock block) {
  return kBlockNames[static_cast<std::size_t>(block)];
}

ModeBlock BlockOf(int state) {
  if (state < kBeta0) return ModeBlock::kBody;
  if (state < kLambda0) {
    const bool flap = state < kZeta0;
    const int k =
        (state - (flap ? kBeta0 : kZeta0)) % 4;  // 0, 1c, 1s, 2 (displacements, then rates)
    const int base = flap ? static_cast<int>(ModeBlock::kFlapCollective)
                          : static_cast<int>(ModeBlock::kLagCollective);
    return static_cast<ModeBlock>(base + (k == 0 ? 0 : k == 3 ? 2 : 1));
  }
  if (state == kLambda0) return ModeBlock::kInflowCollective;
  if (state < kPhiCmd) return ModeBlock::kInflowCyclic;
  return ModeBlock::kFcs;
}

void ModeOptions::Validate() const {
  if (!(min_share > 0.0 && min_share < 1.0))
    throw std::invalid_argument("modes: min_share must be in (0, 1).");
  if (!(coupled_fraction > 0.0 && coupled_fraction <= 1.0)) {
    throw std::invalid_argument("modes: coupled_fraction must be in (0, 1].");
  }
  if (!(continuation_weight >= 0.0 && continuation_weight <= 10.0)) {
    throw std::invalid_argument("modes: continuation_weight must be in [0, 10].");
  }
}

const Mode* ModeSet::LeastStable(RotorGroup g) const {
  const RotorGroupIdentification& id = (*this)[g];
  if (!id.identified) return nullptr;
  const Mode* worst = &modes[static_cast<std::size_t>(id.mode)];
  if (id.second_root >= 0 && modes[static_cast<std::size_t>(id.second_root)].eigenvalue.real() >
                                 worst->eigenvalue.real()) {
    worst = &modes[static_cast<std::size_t>(id.second_root)];
  }
  for (int k : id.coupled_modes) {
    const Mode& m = modes[static_cast<std::size_t>(k)];
    if (m.eigenvalue.real() > worst->eigenvalue.real()) worst = &m;
  }
  return worst;
}

ModeSet ComputeModes(const LinearModel& model, double omega_rad_s, const ModeOptions& options) {
  options.Validate();
  const int n = model.NumStates();
  std::vector<int> st = options.states;
  if (st.empty()) {
    if (n > kNumStates)
      throw std::invalid_argument("modes: the model has more states than the state table.");
    st.resize(static_cast<std::size_t>(n));
    std::iota(st.begin(), st.end(), 0);
  }
  if (static_cast<int>(st.size()) != n)
    throw std::invalid_argument("modes: the state map does not match the model's size.");
  std::vector<int> pos(kNumStates, -1);  // model index of each state-table state
  for (int i = 0; i < n; ++i) {
    const int s = st[static_cast<std::size_t>(i)];
    if (s < 0 || s >= kNumStates || pos[static_cast<std::size_t>(s)] >= 0) {
      throw std::invalid_argument("modes: the state map must list distinct state-table indices.");
    }
    pos[static_cast<std::size_t>(s)] = i;
  }
  if (options.reference) {
    for (const Mode& m : options.reference->modes) {
      if (m.eigenvector.size() != n)
        throw std::invalid_argument(
            "modes: the reference modes belong to a model of another size.");
    }
  }

  ModeSet out;
  for (RotorGroup g : AllRotorGroups()) out.rotor[static_cast<std::size_t>(g)].group = g;
  auto fail_all = [&](const std::string& why) {
    out.modes.clear();
    out.message = why;
    for (auto& id : out.rotor) id.reason = why;
    return out;
  };
  if (n == 0) return fail_all("the model has no states.");
  if (!model.A.allFinite()) return fail_all("the state matrix is not finite.");

  // The command-model states of the closed loop are driven by the pilot only: when no airframe
  // state feeds them (A block-triangular), their exact poles are computed on their own block.
  std::vector<int> fcs_rows, air_rows;
  for (int i = 0; i < n; ++i)
    (BlockOf(st[static_cast<std::size_t>(i)]) == ModeBlock::kFcs ? fcs_rows : air_rows)
        .push_back(i);
  bool split = !fcs_rows.empty() && !air_rows.empty();
  const double scale = std::max(model.A.cwiseAbs().maxCoeff(), 1e-300);
  for (int i : fcs_rows) {
    for (int j : air_rows) split = split && std::abs(model.A(i, j)) <= 1e-14 * scale;
  }
  std::vector<BlockModes> blocks;
  if (split) {
    blocks.push_back({air_rows, {}, {}, {}, {}});
    blocks.push_back({fcs_rows, {}, {}, {}, {}});
  } else {
    std::vector<int> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), 0);
    blocks.push_back({all, {}, {}, {}, {}});
  }
  for (BlockModes& b : blocks) {
    if (!Decompose(model.A, b)) return fail_all("the eigenvalue solver did not converge.");
  }

  const auto& table = StateTable();
  std::vector<Mode> modes;
  std::vector<Eigen::VectorXd> parts;  // each mode's participation per model state, sums to 1
  for (const BlockModes& b : blocks) {
    const auto nb = static_cast<Eigen::Index>(b.rows.size());
    for (Eigen::Index k = 0; k < nb; ++k) {
      std::complex<double> l = b.lambda[k];
      // A repeated real root (the linked command-model poles form a Jordan block) comes back as a
      // pair with an imaginary part of order sqrt(machine epsilon): list it as two real roots.
      const bool numerically_real = std::abs(l.imag()) < 1e-6 * std::max(1.0, std::abs(l));
      if (numerically_real) l = {l.real(), 0.0};
      if (!numerically_real && l.imag() < 0.0) continue;  // keep one of each complex pair
      Mode md;
      SetEigenvalue(md, l, omega_rad_s);
      md.participation_reliable = b.reliable[static_cast<std::size_t>(k)];
      Eigen::VectorXd part = Eigen::VectorXd::Zero(n);
      md.eigenvector = Eigen::VectorXcd::Zero(n);
      for (Eigen::Index i = 0; i < nb; ++i) {
        const int row = b.rows[static_cast<std::size_t>(i)];
        part[row] =
            md.participation_reliable ? std::abs(b.W(k, i) * b.V(i, k)) : std::norm(b.V(i, k));
        md.eigenvector[row] = b.V(i, k);
      }
      const double vnorm = md.eigenvector.norm();
      if (vnorm > 0) md.eigenvector /= vnorm;
      const double total = part.sum();
      if (total > 0) part /= total;
      for (int i = 0; i < n; ++i) {
        const int s = st[static_cast<std::size_t>(i)];
        md.group_participation[static_cast<std::size_t>(
            table[static_cast<std::size_t>(s)].group)] += part[i];
        md.block_participation[static_cast<std::size_t>(BlockOf(s))] += part[i];
      }
      // Signed whirl of the cyclic pair (file comment): + forward, - backward, 0 for a planar
      // motion.
      auto whirl = [&](int c_state, int s_state) {
        const int ic = pos[static_cast<std::size_t>(c_state)],
                  is = pos[static_cast<std::size_t>(s_state)];
        if (ic < 0 || is < 0) return 0.0;
        const std::complex<double> c = md.eigenvector[ic], s = md.eigenvector[is], j(0.0, 1.0);
        const double f = std::norm(c + j * s), bk = std::norm(c - j * s);
        return f + bk > 0 ? l.imag() * (f - bk) / (f + bk) : 0.0;
      };
      md.flap_whirl_rad_s = whirl(kBeta1c, kBeta1s);
      md.lag_whirl_rad_s = whirl(kZeta1c, kZeta1s);
      // Provisional dominant state (overall, a model index); refined for the final group below.
      Eigen::Index dom = 0;
      part.maxCoeff(&dom);
      md.dominant_state = static_cast<int>(dom);
      modes.push_back(std::move(md));
      parts.push_back(std::move(part));
    }
  }

  // The assignment: one row per rotor group and per inflow block, one column per candidate mode.
  const auto nm = static_cast<int>(modes.size());
  std::vector<int> candidates;
  for (int k = 0; k < nm; ++k) {
    const Mode& m = modes[static_cast<std::size_t>(k)];
    if (m.participation_reliable &&
        m.block_participation[static_cast<std::size_t>(ModeBlock::kFcs)] < 0.5)
      candidates.push_back(k);
  }
  const int nc = static_cast<int>(candidates.size());
  Eigen::MatrixXd share = Eigen::MatrixXd::Zero(kNumScoreRows, std::max(nc, kNumScoreRows));
  for (int c = 0; c < nc; ++c) {
    const Mode& m = modes[static_cast<std::size_t>(candidates[static_cast<std::size_t>(c)])];
    for (RotorGroup g : AllRotorGroups())
      share(static_cast<int>(g), c) = GroupShare(m, g, omega_rad_s);
    share(kInflowCyclicRow, c) =
        m.block_participation[static_cast<std::size_t>(ModeBlock::kInflowCyclic)];
    share(kInflowCollectiveRow, c) =
        m.block_participation[static_cast<std::size_t>(ModeBlock::kInflowCollective)];
  }
  Eigen::MatrixXd score = share;
  if (options.reference && options.continuation_weight > 0.0) {
    for (RotorGroup g : AllRotorGroups()) {
      const RotorGroupIdentification& ref = (*options.reference)[g];
      if (!ref.identified) continue;
      out.rotor[static_cast<std::size_t>(g)].continued = true;
      const Eigen::VectorXcd& r =
          options.reference->modes[static_cast<std::size_t>(ref.mode)].eigenvector;
      // Multiplicative, and only for modes that could be the group's own, so that the reference
      // reorders the group's candidates but never pulls it onto a mode that is not its own.
      for (int c = 0; c < nc; ++c) {
        if (share(static_cast<int>(g), c) < options.min_share) continue;
        const Mode& m = modes[static_cast<std::size_t>(candidates[static_cast<std::size_t>(c)])];
        score(static_cast<int>(g), c) *= 1.0 + options.continuation_weight * Mac(r, m.eigenvector);
      }
    }
  }
  const std::vector<int> column = MaximumScoreAssignment(score);
  std::vector<int> owner(static_cast<std::size_t>(nm), -1);  // score row that claims each mode
  for (int row = 0; row < kNumScoreRows; ++row) {
    const int c = column[static_cast<std::size_t>(row)];
    if (c < 0 || c >= nc || share(row, c) < options.min_share) continue;
    owner[static_cast<std::size_t>(candidates[static_cast<std::size_t>(c)])] = row;
  }
  for (RotorGroup g : AllRotorGroups()) {
    RotorGroupIdentification& id = out.rotor[static_cast<std::size_t>(g)];
    const int row = static_cast<int>(g);
    const int c = column[static_cast<std::size_t>(row)];
    if (c >= 0 && c < nc && share(row, c) >= options.min_share) {
      id.identified = true;
      id.mode = candidates[static_cast<std::size_t>(c)];
      id.share = share(row, c);
      Mode& m = modes[static_cast<std::size_t>(id.mode)];
      m.rotor_group = g;
      continue;
    }
    const std::string block(ModeBlockName(BlockOfGroup(g)));
    if (pos[kBeta0] < 0 && pos[kZeta0] < 0) {
      id.reason = "the model has no rotor states.";
      continue;
    }
    double best = 0.0;
    for (int k = 0; k < nc; ++k) best = std::max(best, share(row, k));
    const bool cyclic =
        BlockOfGroup(g) == ModeBlock::kFlapCyclic || BlockOfGroup(g) == ModeBlock::kLagCyclic;
    id.reason = fmt::format(
        "no mode of its own carries {} of the {} states{} (the largest such share is {}{})",
        Percent(options.min_share), block,
        cyclic ? (g == RotorGroup::kFlapProgressive || g == RotorGroup::kLagProgressive
                      ? " whirling forward faster than the rotor"
                      : " whirling slower than the rotor")
               : "",
        Percent(best), best >= options.min_share ? ", in a mode another group takes" : "");
  }
  // A group's two eigenvalues are a complex pair or two real roots: a group (or the inflow's cyclic
  // block) whose own mode is real takes a second real root among the free ones, by the same
  // assignment.
  {
    std::vector<int> rows, free_real;
    for (int row = 0; row < kNumScoreRows; ++row) {
      if (row == kInflowCollectiveRow) continue;  // one state, one root
      const int c = column[static_cast<std::size_t>(row)];
      if (c < 0 || c >= nc || share(row, c) < options.min_share) continue;
      if (modes[static_cast<std::size_t>(candidates[static_cast<std::size_t>(c)])]
              .damped_frequency_rad_s == 0.0)
        rows.push_back(row);
    }
    for (int c = 0; c < nc; ++c) {
      const int k = candidates[static_cast<std::size_t>(c)];
      if (owner[static_cast<std::size_t>(k)] < 0 &&
          modes[static_cast<std::size_t>(k)].damped_frequency_rad_s == 0.0)
        free_real.push_back(c);
    }
    if (!rows.empty() && !free_real.empty()) {
      Eigen::MatrixXd s2 =
          Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()),
                                static_cast<Eigen::Index>(std::max(rows.size(), free_real.size())));
      for (std::size_t r = 0; r < rows.size(); ++r) {
        for (std::size_t c = 0; c < free_real.size(); ++c)
          s2(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
              share(rows[r], free_real[c]);
      }
      const std::vector<int> col2 = MaximumScoreAssignment(s2);
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const int c2 = col2[r];
        if (c2 < 0 || c2 >= static_cast<int>(free_real.size())) continue;
        const int c = free_real[static_cast<std::size_t>(c2)];
        if (share(rows[r], c) < options.min_share) continue;
        const int k = candidates[static_cast<std::size_t>(c)];
        owner[static_cast<std::size_t>(k)] = rows[r];
        if (rows[r] < kNumRotorGroups) {
          out.rotor[static_cast<std::size_t>(rows[r])].second_root = k;
          modes[static_cast<std::size_t>(k)].rotor_group = static_cast<RotorGroup>(rows[r]);
        }
      }
    }
  }
  // Coupled modes: free modes that carry a large part of an identified group's content.
  for (int c = 0; options.coupled_modes && c < nc; ++c) {
    const int k = candidates[static_cast<std::size_t>(c)];
    if (owner[static_cast<std::size_t>(k)] >= 0) continue;
    int best_group = -1;
    double best_rel = 0.0;
    for (RotorGroup g : AllRotorGroups()) {
      const RotorGroupIdentification& id = out.rotor[static_cast<std::size_t>(g)];
      const double s = share(static_cast<int>(g), c);
      if (!id.identified || s < options.min_share) continue;
      const double rel = s / id.share;
      if (rel >= options.coupled_fraction && rel > best_rel) {
        best_rel = rel;
        best_group = static_cast<int>(g);
      }
    }
    if (best_group < 0) continue;
    Mode& m = modes[static_cast<std::size_t>(k)];
    m.rotor_group = static_cast<RotorGroup>(best_group);
    m.coupled = true;
    owner[static_cast<std::size_t>(k)] = best_group;
  }

  // Groups and names.
  for (int k = 0; k < nm; ++k) {
    Mode& m = modes[static_cast<std::size_t>(k)];
    const bool osc = m.damped_frequency_rad_s > 1e-9;
    const int row = owner[static_cast<std::size_t>(k)];
    if (m.rotor_group) {
      m.group = IsFlap(*m.rotor_group) ? StateGroup::kFlap : StateGroup::kLag;
    } else if (row == kInflowCyclicRow || row == kInflowCollectiveRow) {
      m.group = StateGroup::kInflow;
    } else {
      // Not a rotor mode: the largest non-rotor group, unless the rotor is most of it (then it is
      // shown with the rotor as not identified; the closed-loop constraint still covers it).
      const auto& gp = m.group_participation;
      const auto gmax = std::max_element(gp.begin(), gp.end());
      m.group = static_cast<StateGroup>(gmax - gp.begin());
    }
    // The dominant state within the mode's group (the overall one if the group has no state).
    const Eigen::VectorXd& part = parts[static_cast<std::size_t>(k)];
    int dom = -1;
    for (int i = 0; i < n; ++i) {
      if (table[static_cast<std::size_t>(st[static_cast<std::size_t>(i)])].group != m.group)
        continue;
      if (dom < 0 || part[i] > part[dom]) dom = i;
    }
    if (dom < 0) dom = m.dominant_state;
    m.dominant_state = st[static_cast<std::size_t>(dom)];
    if (m.rotor_group) {
      m.name = std::string(RotorGroupName(*m.rotor_group));
      if (m.coupled) m.name += " (coupled)";
      continue;
    }
    switch (m.group) {
      case StateGroup::kRigidBody:
        m.name = RigidBodyName(m.dominant_state, osc);
        break;
      case StateGroup::kFlap:
      case StateGroup::kLag: {
        const auto& bp = m.block_participation;
        const auto bmax = std::max_element(bp.begin() + 1, bp.begin() + 7);
        m.name = fmt::format("{} (not identified)",
                             ModeBlockName(static_cast<ModeBlock>(bmax - bp.begin())));
        break;
      }
      case StateGroup::kInflow:
        m.name = fmt::format("inflow {}",
                             table[static_cast<std::size_t>(m.dominant_state)].name.substr(6));
        break;
      case StateGroup::kFcs:
        m.name = m.dominant_state <= kPCmd   ? "FCS roll command"
                 : m.dominant_state <= kQCmd ? "FCS pitch command"
                                             : "FCS yaw command";
        break;
    }
  }

  // Sort (by group, then frequency) and renumber the identification.
  std::vector<int> order(static_cast<std::size_t>(nm));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Mode& x = modes[static_cast<std::size_t>(a)];
    const Mode& y = modes[static_cast<std::size_t>(b)];
    if (x.group != y.group) return x.group < y.group;
    return x.natural_frequency_rad_s < y.natural_frequency_rad_s;
  });
  std::vector<int> new_index(static_cast<std::size_t>(nm));
  for (int i = 0; i < nm; ++i)
    new_index[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i;
  out.modes.reserve(static_cast<std::size_t>(nm));
  for (int i : order) out.modes.push_back(std::move(modes[static_cast<std::size_t>(i)]));
  for (auto& id : out.rotor) {
    if (id.identified) id.mode = new_index[static_cast<std::size_t>(id.mode)];
    if (id.second_root >= 0) id.second_root = new_index[static_cast<std::size_t>(id.second_root)];
  }
  for (int i = 0; i < nm; ++i) {
    const Mode& m = out.modes[static_cast<std::size_t>(i)];
    if (m.rotor_group && m.coupled)
      out.rotor[static_cast<std::size_t>(*m.rotor_group)].coupled_modes.push_back(i);
  }
  return out;
}

const Mode* LeastStable(const std::vector<Mode>& modes, bool (*pred)(const Mode&)) {
  const Mode* best = nullptr;
  for (const Mode& m : modes) {
    if (pred(m) && (!best || m.eigenvalue.real() > best->eigenvalue.real())) best = &m;
  }
  return best;
}

void SetEigenvalue(Mode& md, std::complex<double> l, double omega_rad_s) {
  md.eigenvalue = l;
  md.natural_frequency_rad_s = std::abs(l);
  md.damped_frequency_rad_s = std::abs(l.imag());
  md.frequency_per_rev = md.damped_frequency_rad_s / omega_rad_s;
  md.damping_ratio = md.natural_frequency_rad_s > 0 ? -l.real() / md.natural_frequency_rad_s : 1.0;
}

EigenvalueDerivatives DifferentiateEigenvalues(const Eigen::MatrixXd& A,
                                               const std::vector<Mode>& modes,
                                               const std::vector<Eigen::MatrixXd>& dA) {
  using Complex = std::complex<double>;
  const Eigen::Index n = A.rows(), nm = static_cast<Eigen::Index>(modes.size());
  const auto nd = static_cast<Eigen::Index>(dA.size());
  EigenvalueDerivatives out;
  out.d_lambda.setConstant(nm, nd, Complex(std::nan(""), std::nan("")));
  out.reason.assign(modes.size(), {});
  const Eigen::MatrixXcd Ac = A.cast<Complex>();
  const double scale = std::max(A.cwiseAbs().maxCoeff(), 1e-300);
  for (Eigen::Index k = 0; k < nm; ++k) {
    const Complex l = modes[static_cast<std::size_t>(k)].eigenvalue;
    // Inverse iteration a little off the eigenvalue: two steps reach the eigenvectors to
    // round-off for a simple eigenvalue (the shift's distance is ~1e-9 of the spectrum's scale).
    const Complex shift = l + Complex(1e-9, 1e-9) * std::max(1.0, std::abs(l));
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Ac - shift * Eigen::MatrixXcd::Identity(n, n));
    Eigen::VectorXcd v = Eigen::VectorXcd::Ones(n), w = Eigen::VectorXcd::Ones(n);
    for (int it = 0; it < 3; ++it) {
      v = lu.solve(v).normalized();
      // (A - shift)^H w = b through the LU of A - shift: solve with the adjoint.
      w = lu.adjoint().solve(w).normalized();
    }
    const double residual = std::max((Ac * v - l * v).norm(), (Ac.adjoint() * w - std::conj(l) * w).norm());
    const Complex wv = w.dot(v);  // w^H v
    auto& why = out.reason[static_cast<std::size_t>(k)];
    if (!v.allFinite() || !w.allFinite() || residual > 1e-7 * scale) {
      why = "its eigenvectors could not be computed (inverse iteration did not converge)";
    } else if (std::abs(wv) < 1e-8) {
      why = "the eigenvalue is defective or nearly so (repeated root): it has no derivative";
    }
    if (!why.empty()) continue;
    for (Eigen::Index d = 0; d < nd; ++d) {
      out.d_lambda(k, d) = w.dot(dA[static_cast<std::size_t>(d)].cast<Complex>() * v) / wv;
    }
  }
  return out;
}

}  // namespace rotorhq
