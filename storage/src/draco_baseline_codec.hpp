#pragma once
// The Draco calls both baselines (draco_baseline.cpp, draco_attribute_baseline.cpp) share: the
// argument checks, the compression level, and one timed encode followed by a timed decode of
// the bytes (which checks that Draco reads its own stream back).

#include "pmc/codec/status.hpp"
#include "pmc/storage/draco_baseline.hpp"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <memory>
#include <vector>

namespace pmc::storage {

// invalid_argument naming `what` ("Draco quantization bits") outside 1..30.
Status check_draco_bits(int bits, const char* what);
// invalid_argument outside 0..10.
Status check_draco_level(int compression_level);

// draco_encoder's mapping of its -cl option: speed = 10 - level.
void set_draco_level(draco::Encoder& encoder, int compression_level);

struct DracoCoded {
    DracoSize size;
    std::vector<char> bytes;
    std::unique_ptr<draco::Mesh> decoded;
};

// internal with Draco's message when it cannot encode the mesh or decode its own stream.
Result<DracoCoded> encode_and_decode(const draco::Mesh& mesh, draco::Encoder& encoder);

}  // namespace pmc::storage
