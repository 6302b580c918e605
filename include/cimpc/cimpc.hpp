#pragma once

// Umbrella header: every module that needs Eigen only. Headers under cimpc/io/ and
// cimpc/idto/sparse_solver.hpp need extra libraries and are included on their own.

#include "cimpc/version.hpp"
#include "cimpc/fwd.hpp"

#include "cimpc/core/assert.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"

#include "cimpc/spatial/inertia.hpp"
#include "cimpc/spatial/motion.hpp"
#include "cimpc/spatial/quaternion.hpp"
#include "cimpc/spatial/skew.hpp"
#include "cimpc/spatial/transform.hpp"

#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/frame.hpp"
#include "cimpc/multibody/joint.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/multibody/sample_models.hpp"

#include "cimpc/algorithm/aba.hpp"
#include "cimpc/algorithm/aba_derivatives.hpp"
#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/crba.hpp"
#include "cimpc/algorithm/inverse_kinematics.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"
#include "cimpc/algorithm/rnea_derivatives.hpp"
