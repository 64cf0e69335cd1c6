#pragma once
// The emulated plant's state vector: one fixed-size vector, each component owning a slice.
// Adding a state means adding its index here and its rate in HydraulicJoint::Derivative.

#include <Eigen/Core>

namespace hydroarc {

enum StateIndex : int {
  kQ = 0,      ///< rad, joint angle (drive side; what the encoder reads)       structure
  kQdot,       ///< rad/s                                                         structure
  kP1,         ///< Pa (absolute), head-side chamber                              cylinder
  kP2,         ///< Pa (absolute), rod-side chamber                               cylinder
  kXv,         ///< -, spool position, 1 = fully open towards P-A                 valve
  kXvDot,      ///< 1/s                                                           valve
  kZ,          ///< rad, LuGre bristle deflection                                 friction
  kAge,        ///< s, contact age of the seals (friction memory)                 friction
  kPs,         ///< Pa (absolute), supply pressure at the valve's P port          supply
  kQLink,      ///< rad, angle of the swung links (flexible arm; = kQ when rigid) structure
  kQLinkDot,   ///< rad/s                                                         structure
  kStateSize
};
using JointState = Eigen::Matrix<double, kStateSize, 1>;

}  // namespace hydroarc
