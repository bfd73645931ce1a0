#pragma once
/// \file
/// Modes of a linearized model and the identification of the rotor's eight multiblade mode groups.
///
/// Each mode's content is measured by its participation factors p_ik = |w_ki v_ik| (v the right, w
/// the left eigenvector; unit-free, so independent of how states are scaled), summed over the
/// multiblade blocks of the state table (ModeBlock) and normalized to sum to 1. The cyclic blocks
/// are split by the whirl of the eigenvector's 1c/1s components: with z = x1c + i x1s the tip-path
/// (or lag) tilt, an eigenvector of lambda = sigma + i omega whirls forward (with the rotor) at
/// omega_w = omega (|c + i s|^2
/// - |c - i s|^2) / (|c + i s|^2 + |c - i s|^2); a forward whirl at omega_w appears in the rotating
/// frame at |Omega - omega_w|, a backward one at Omega + |omega_w|, so a cyclic mode is progressive
/// (omega_w = Omega + omega_rotating) when omega_w > Omega and regressive otherwise.
///
/// The groups are then assigned by one maximum-score assignment over all modes (Hungarian method),
/// each group taking a distinct mode: the flap and lag collective, regressive, progressive and
/// differential groups score their own block's share, and the inflow's collective and cyclic blocks
/// compete for the modes too, so that a mixed flap-inflow root goes to the inflow when the inflow
/// is the larger part of it. A mode that is not assigned but carries a large part of a group's
/// content (at least `coupled_fraction` of the group's own mode's share, and at least `min_share`)
/// is a *coupled* mode of that group: typically the regressive flap, whose content is split between
/// two coupled body-flap modes (roll and pitch). A group whose best mode carries less than
/// `min_share` of its states is not identified and says why.
///
/// Continuation: with a reference (the modes of a neighbouring design), every group's score is
/// raised by the modal assurance criterion between its reference eigenvector and each candidate, so
/// that a group keeps following the same mode where two modes share its content almost equally.

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/analysis/linear_model.hpp"
#include "core/model/state.hpp"

namespace rotorhq {

/// The eight rotor mode groups, in the order of the rotor-stability constraints.
enum class RotorGroup : int {
  kFlapCollective = 0,
  kFlapRegressive,
  kFlapProgressive,
  kFlapDifferential,
  kLagCollective,
  kLagRegressive,
  kLagProgressive,
  kLagDifferential,
};
inline constexpr int kNumRotorGroups = 8;

/// "flap collective", "lag regressive", ...
std::string_view RotorGroupName(RotorGroup group);
/// Every group, in order.
const std::array<RotorGroup, kNumRotorGroups>& AllRotorGroups();

/// Multiblade blocks of the state table over which participation is summed (each block holds the
/// displacements and their rates).
enum class ModeBlock : int {
  kBody = 0,          ///< u v w p q r phi theta psi
  kFlapCollective,    ///< beta0
  kFlapCyclic,        ///< beta1c, beta1s
  kFlapDifferential,  ///< beta2
  kLagCollective,     ///< zeta0
  kLagCyclic,         ///< zeta1c, zeta1s
  kLagDifferential,   ///< zeta2
  kInflowCollective,  ///< lambda0
  kInflowCyclic,      ///< lambda1c, lambda1s
  kFcs,               ///< command-model states
};
inline constexpr int kNumModeBlocks = 10;

/// "body", "flap cyclic", ...
std::string_view ModeBlockName(ModeBlock block);
/// The block of a state-table index.
ModeBlock BlockOf(int state);

struct Mode {
  std::complex<double> eigenvalue;     ///< 1/s
  double natural_frequency_rad_s = 0;  ///< |lambda|
  double damped_frequency_rad_s = 0;   ///< |Im lambda|
  double frequency_per_rev = 0;        ///< damped frequency / Omega
  double damping_ratio = 0;  ///< -Re(lambda) / |lambda| (1 for a stable real root, <0 unstable)
  /// The flap or lag group of an identified rotor mode; otherwise the non-rotor group with the
  /// largest participation (or flap/lag for an unidentified mode that is mostly rotor).
  StateGroup group = StateGroup::kRigidBody;
  std::string name;  ///< e.g. "lag regressive", "flap progressive", "roll", "FCS pitch command"
  int dominant_state = 0;  ///< state-table index of the state with the largest participation
  std::array<double, 5> group_participation{};               ///< indexed by StateGroup, sums to 1
  std::array<double, kNumModeBlocks> block_participation{};  ///< indexed by ModeBlock, sums to 1
  /// Signed whirl frequency of the flap (beta1c, beta1s) and lag (zeta1c, zeta1s) components,
  /// rad/s: positive forward (with the rotor), 0 for a real root or a mode without those
  /// components.
  double flap_whirl_rad_s = 0;
  double lag_whirl_rad_s = 0;
  /// The rotor group this mode belongs to (its own mode, or a coupled one); empty for other modes.
  std::optional<RotorGroup> rotor_group;
  bool coupled = false;  ///< a coupled mode of rotor_group, not the group's own mode
  /// False when the eigenvector basis is too ill-conditioned for participation factors (a defective
  /// eigenvalue): the shares then come from the right eigenvector alone and the mode is not
  /// identified.
  bool participation_reliable = true;
  /// Right eigenvector over the model's states (of the root with Im >= 0), unit 2-norm; for a
  /// command-model pole split off a block-triangular closed loop, its command-model part only.
  Eigen::VectorXcd eigenvector;
  bool rotor() const { return rotor_group.has_value(); }
};

/// How one rotor group was identified.
struct RotorGroupIdentification {
  RotorGroup group = RotorGroup::kFlapCollective;
  bool identified = false;
  int mode = -1;         ///< index into ModeSet::modes of the group's own mode
  int second_root = -1;  ///< when the own mode is a real root: the group's other real root, if any
  std::vector<int> coupled_modes;  ///< further modes sharing the group's content
  double share = 0;        ///< the own mode's participation share of the group's block (0..1)
  bool continued = false;  ///< the assignment had a reference eigenvector for this group
  std::string reason;      ///< why the group is not identified (one sentence)
};

/// The modes of one model and the identification of its rotor groups.
struct ModeSet {
  std::vector<Mode> modes;  ///< sorted by group, then by natural frequency
  std::array<RotorGroupIdentification, kNumRotorGroups> rotor;
  std::string message;  ///< why there are no modes at all (non-finite matrix, solver failure)
  const RotorGroupIdentification& operator[](RotorGroup g) const {
    return rotor[static_cast<std::size_t>(g)];
  }
  /// The group's least stable mode (its own or a coupled one); nullptr when not identified.
  const Mode* LeastStable(RotorGroup g) const;
};

struct ModeOptions {
  /// The state-table index of each model state; empty: the model's states are the first NumStates()
  /// rows of the state table (the 34-state closed loop, the 28-state bare airframe). E.g. {9, ...,
  /// 27} for a model of the rotor and inflow with the body held.
  std::vector<int> states;
  /// The modes of a neighbouring design of the same model (continuation); nullptr: none.
  const ModeSet* reference = nullptr;
  /// A group's own mode must carry at least this share of the group's block.
  double min_share = 0.2;
  /// A further mode carrying at least this fraction of the own mode's share (and min_share) is
  /// coupled.
  double coupled_fraction = 0.5;
  /// Whether free modes that share a group's content become its coupled modes.
  bool coupled_modes = true;
  /// Continuation: a candidate's score (its share of the group) is multiplied by 1 + weight * MAC
  /// with the group's reference eigenvector (modal assurance criterion, 0..1).
  double continuation_weight = 1.0;
  /// Throws std::invalid_argument for a setting out of range.
  void Validate() const;
};

/// Modes of `model` with its rotor groups identified. One entry per complex-conjugate pair (Im >=
/// 0) and per real root. `omega_rad_s` is the rotor speed (for the /rev column and the
/// regressive/progressive split). A closed loop whose command-model states are not driven by the
/// airframe (block-triangular A) is split: the command-model poles are computed on their own block,
/// exactly, so that their repeated roots (Jordan blocks of the linked poles) cannot spoil the
/// airframe's eigenvectors. Never throws for numerical trouble (a non-finite matrix or a solver
/// failure gives no modes, every group not identified and `message`); throws std::invalid_argument
/// for a model larger than the state table, a bad state map or a reference of another size.
ModeSet ComputeModes(const LinearModel& model, double omega_rad_s, const ModeOptions& options = {});

/// The least stable mode (largest real part) among those satisfying `pred`; nullptr if none.
const Mode* LeastStable(const std::vector<Mode>& modes, bool (*pred)(const Mode&));

/// Sets a mode's eigenvalue and the quantities that follow from it alone (frequencies, /rev,
/// damping ratio); its identification and eigenvector are left as they are.
void SetEigenvalue(Mode& mode, std::complex<double> lambda, double omega_rad_s);

/// Derivatives of the modes' eigenvalues along the directions of `dA` (one derivative of A per
/// direction), for simple eigenvalues: d lambda = w^H dA v / (w^H v), v and w the right and left
/// eigenvectors of A for lambda (inverse iteration from each mode's eigenvalue). `modes` are those
/// ComputeModes returned for A.
struct EigenvalueDerivatives {
  /// modes x directions; a mode whose eigenvalue is (nearly) defective, e.g. the linked
  /// command-model poles' double root, has no derivative: its row is NaN and `reason` says why.
  Eigen::MatrixXcd d_lambda;
  std::vector<std::string> reason;  ///< per mode, empty when its row is valid
};
EigenvalueDerivatives DifferentiateEigenvalues(const Eigen::MatrixXd& A,
                                               const std::vector<Mode>& modes,
                                               const std::vector<Eigen::MatrixXd>& dA);

}  // namespace rotorhq
