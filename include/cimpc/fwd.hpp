#pragma once

namespace cimpc {

template <typename Scalar>
struct ModelTpl;
template <typename Scalar>
struct DataTpl;
template <typename Scalar>
struct FrameTpl;
template <typename Scalar>
struct TransformTpl;
template <typename Scalar>
struct InertiaTpl;

using Model = ModelTpl<double>;
using Data = DataTpl<double>;
using Frame = FrameTpl<double>;
using Transform = TransformTpl<double>;
using Inertia = InertiaTpl<double>;

}  // namespace cimpc
