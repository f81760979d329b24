#pragma once
// Motion -> glTF 2.0 binary (.glb): the head as a skinned, morphable mesh plus one animation, for
// three.js, Blender, Unity, Unreal and every other glTF viewer. Layout (docs/FORMATS.md):
//   mesh    POSITION, NORMAL, COLOR_0 (when the head has vertex colours), JOINTS_0/WEIGHTS_0 (the
//           head's LBS weights, at most 4 joints a vertex), indices; one morph target per
//           expression coefficient of the motion (POSITION and NORMAL deltas at weight 1), names in
//           mesh.extras.targetNames (the head's ARKit names, or exp_000... for FLAME)
//   skin    joints root -> neck -> {jaw, eye_left, eye_right} (the head's kinematic tree), node
//           translations = rest joint offsets, inverseBindMatrices = translation(-J)
//   anim    "motion": morph weights of the mesh node and rotations (quaternions from the
//           axis-angle poses) of root, neck and jaw; LINEAR, times frame / fps seconds. When the
//           head's joints move with the expression (FLAME's J_regressor), joint translations are
//           animated too, so that the skinning equals HeadModel::vertices() at every frame.
// What glTF cannot express: FLAME's pose-corrective blendshapes B_P(theta). They are left out;
// max_pose_corrective_offset() bounds the difference (0 for t2s-head-v1, which has none).
// Units: metres, y up, the face looking along +z (FLAME's frame is glTF's).
#include <filesystem>

#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

// Writes `out` atomically. Throws UserError when the motion has more expression coefficients than
// the head, or expression names that differ from the head's. Logs the bound on the omitted pose
// correctives when it is not zero. Thread-safe (reads only its arguments).
void write_glb(const std::filesystem::path& out, const MotionSequence& motion, const HeadModel& head);

// Upper bound (metres) on how far any vertex of any frame of the glb's skinning lies from
// HeadModel::vertices(): the largest per-vertex offset of the pose correctives P * vec(R_j - I)
// over the motion's frames (skinning blends rotations, which cannot lengthen an offset). 0 when the
// head has no pose correctives.
float max_pose_corrective_offset(const MotionSequence& motion, const HeadModel& head);

}  // namespace t2s
