#include "draco_baseline_codec.hpp"

#include <draco/compression/decode.h>

#include <chrono>
#include <string>

namespace pmc::storage {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Status check_draco_bits(int bits, const char* what) {
    if (bits < 1 || bits > 30) {
        return make_error(ErrorCode::invalid_argument,
                          std::string(what) + " " + std::to_string(bits) + " outside 1..30");
    }
    return {};
}

Status check_draco_level(int compression_level) {
    if (compression_level < 0 || compression_level > 10) {
        return make_error(
            ErrorCode::invalid_argument,
            "Draco compression level " + std::to_string(compression_level) + " outside 0..10");
    }
    return {};
}

void set_draco_level(draco::Encoder& encoder, int compression_level) {
    const int speed = 10 - compression_level;
    encoder.SetSpeedOptions(speed, speed);
}

Result<DracoCoded> encode_and_decode(const draco::Mesh& mesh, draco::Encoder& encoder) {
    DracoCoded coded;
    const auto encode_start = std::chrono::steady_clock::now();
    draco::EncoderBuffer buffer;
    const draco::Status encoded = encoder.EncodeMeshToBuffer(mesh, &buffer);
    coded.size.encode_seconds = seconds_since(encode_start);
    if (!encoded.ok()) {
        return make_error(ErrorCode::internal,
                          std::string("Draco cannot encode the mesh: ") + encoded.error_msg());
    }
    coded.size.bytes = buffer.size();

    const auto decode_start = std::chrono::steady_clock::now();
    draco::DecoderBuffer in;
    in.Init(buffer.data(), buffer.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    coded.size.decode_seconds = seconds_since(decode_start);
    if (!decoded.ok()) {
        return make_error(ErrorCode::internal, std::string("Draco cannot decode its own stream: ") +
                                                   decoded.status().error_msg());
    }
    coded.decoded = std::move(decoded).value();
    coded.bytes = std::move(*buffer.buffer());
    return coded;
}

}  // namespace pmc::storage
