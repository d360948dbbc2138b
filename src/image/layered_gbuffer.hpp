// Layered OpenEXR G-buffers: Blender's multilayer EXR (passes <view layer>.<pass>.<channel>
// in world space) read into the view-space GBuffer of SPEC §7 (docs/blender.md, "Blender's passes").
#pragma once

#include <string>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfMultiPartInputFile.h>

#include "primshade/image/gbuffer.hpp"

namespace primshade::image::detail {

// Whether the file is read as layered: it has no N.X channel and either a channel
// <layer>.Normal.X (or Normal.X) or options naming the normal pass.
bool isLayeredExr(const Imf::ChannelList& channels, const GBufferReadOptions& options);

// Reads the layered file's passes into g (width, height and the header attributes already
// set; g.worldToCamera holds the file's worldToCamera attribute as read, OpenEXR's
// convention) and brings them into view space. Throws Error naming the file and the cause.
void readLayeredExr(Imf::MultiPartInputFile& file, const Imf::Header& header, const GBufferReadOptions& options,
                    const std::string& name, GBuffer& g);

}  // namespace primshade::image::detail
