#pragma once
// Motion -> one Wavefront OBJ per frame (dir/frame_000000.obj, ...), for tools that read mesh
// sequences (Blender's "Stop-motion-OBJ", Houdini, MeshLab, scripts): `v` positions in metres,
// `vn` area-weighted unit normals, `f a//a b//b c//c` triangles (1-based, counter-clockwise seen
// from outside). Every vertex of HeadModel::vertices(), so FLAME's pose correctives are included.
#include <filesystem>
#include <string>

#include "think2sing/core/progress.h"
#include "think2sing/head/head-model.h"
#include "think2sing/motion/motion-file.h"

namespace t2s {

// Name of frame `t`'s file: "frame_000042.obj".
std::string obj_frame_name(std::size_t frame);

// Creates `dir` if needed and writes every frame atomically; frames are evaluated in blocks, so
// memory stays bounded for any motion length. Files of a previous, longer export are left alone.
// Progress: (frames written, frames). Throws UserError when the motion has more expression
// coefficients than the head or names them differently, or `dir` cannot be created. Thread-safe.
void write_obj_sequence(const std::filesystem::path& dir, const MotionSequence& motion, const HeadModel& head,
                        const Progress& progress);

}  // namespace t2s
