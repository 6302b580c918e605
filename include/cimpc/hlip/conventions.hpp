#pragma once

// The places where the paper's code, its text and consistency part ways, as one struct with two
// presets (docs/method/hlip.md#as-coded-switches).

namespace cimpc::hlip {

/// Base-height reference convention (docs/method/hlip.md#base-reference).
enum class BaseHeightConvention {
  kAsCoded,         ///< z0 - c_T,z: z0 read as height above the floor
  kAnkleCorrected,  ///< z0 - c_T,z + ankle height: consistent with the leg angles
};

/// What the generator does when a knot's leg IK fails (docs/method/hlip.md#ik-failures).
enum class IkFailureHandling {
  kReusePrevious,  ///< as coded: reuse the previous knot's angles (previous tick's at knot 0)
  kClamp,          ///< clamp reach and angles (IkFailurePolicy::kClamp), smoother
};

/// Arm entries of the references.
enum class ArmReference {
  kZero,      ///< as coded: arms 0 in q and v
  kStanding,  ///< arms held at the standing configuration's values
};

/// Base angular-velocity reference.
enum class BaseAngularVelocity {
  kFromIkQuaternion,   ///< as coded: finite difference of the IK quaternion (zero; no turning)
  kFromBaseReference,  ///< finite difference of the base reference quaternion (w_z when turning)
};

/// How the blend's phi is computed (docs/method/hlip.md#reference-blending).
enum class BlendPhiMode {
  kAsCoded,  ///< base yaw-rate term, clip to [0, phi_max]: the code's behaviour
  kPaper,    ///< z0 term with z0_min, no clip, as the paper writes it
};

/// Every switch between the paper's code and an alternative, in one place. The default-constructed
/// value is the paper's code; the walker takes WalkerParameters::conventions.
struct Conventions {
  /// the gait clock's phase and switch test read the previous tick (docs/method/hlip.md#phase)
  bool lagged_phase = true;
  BaseHeightConvention base_height = BaseHeightConvention::kAsCoded;
  IkFailureHandling ik_failure = IkFailureHandling::kReusePrevious;
  ArmReference arms = ArmReference::kZero;
  BaseAngularVelocity base_angular_velocity = BaseAngularVelocity::kFromIkQuaternion;
  BlendPhiMode blend_phi = BlendPhiMode::kAsCoded;

  /// What the paper's code does, switch by switch.
  static Conventions paper_code() { return Conventions{}; }
  /// cimpc's default: the paper's code, except that the base's angular-velocity reference
  /// follows the base reference, so a planned turn asks the MPC for the yaw rate it commands
  /// (zero, as coded, when the base does not turn).
  static Conventions cimpc_default() {
    Conventions c;
    c.base_angular_velocity = BaseAngularVelocity::kFromBaseReference;
    return c;
  }
  bool operator==(const Conventions&) const = default;
};

}  // namespace cimpc::hlip
