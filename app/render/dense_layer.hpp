// The dense layer: grains and their thinnest contacts rasterised on the CPU when
// grains are drawn a few pixels across (kDenseGrainPixels).
//
// Design note. A software rasteriser (llvmpipe: CI, virtual machines, a laptop
// without a GPU driver) pays a fixed setup cost per primitive: at 10^5 grains in
// a window, 10^5 disks of 2-3 pixels and 1.5 x 10^5 one-pixel contacts took
// 130 ms of a 160 ms frame, whatever their size. Written straight into an image
// here, the same pixels cost a few milliseconds, and one textured quad carries
// them. The arithmetic is the shaders': a disk's coverage and rim are
// disk.frag's, a contact at the one-pixel floor is a one-pixel line in its colour
// map colour (the capsule there is one pixel wide too), and the image is
// premultiplied "over" on a transparent start, which composes with the GPU's
// blending of what is drawn before and after it (the cell background below; the
// wider, stronger contacts and the marks on top) exactly as drawing each
// primitive there would. A test compares it with the GPU path pixel by pixel.
#pragma once

#include "render/draw_list.hpp"

namespace granular::render {

// Moves list.disks and list.lines into list.dense (clipped to list.scissor) and
// clears both; a list without them is left as it is.
void rasterise_dense_layer(DrawList& list);

}  // namespace granular::render
