// Fuzz target serial_bno055: the BNO055 UART response parser fed a byte stream whole and in
// pieces. The same responses must come out either way, each well formed (a data response of
// 1..128 bytes or a status), and every byte is accounted for: in a response, in the garbage
// count, or in the one unfinished response.
#include <vector>

#include "devices/serial/bno055_uart.hpp"
#include "tests/fuzz/fuzz_util.hpp"

namespace {

using imud::serial::bno055_uart::Response;
using imud::serial::bno055_uart::ResponseParser;

struct Run {
    std::vector<Response> responses;
    std::uint64_t garbage = 0;
    std::size_t response_bytes = 0;
};

Run parse(std::span<const std::uint8_t> bytes, std::span<const std::uint8_t> sizes) {
    Run run;
    ResponseParser p;
    imud::fuzz::for_each_piece(bytes, sizes, [&](std::span<const std::uint8_t> piece) {
        while (!piece.empty()) {
            std::size_t used = 0;
            auto r = p.feed(piece, used);
            FUZZ_CHECK(used > 0 && used <= piece.size());
            if (r) {
                FUZZ_CHECK(!r->is_data || (!r->data.empty() && r->data.size() <= 128));
                FUZZ_CHECK(r->is_data || r->data.empty());
                run.response_bytes += r->is_data ? 2 + r->data.size() : 2;
                run.responses.push_back(std::move(*r));
            }
            piece = piece.subspan(used);
        }
    });
    run.garbage = p.garbage_bytes();
    return run;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    imud::fuzz::Input in(data, size);
    const auto sizes = in.take(in.byte() % 8);
    const auto bytes = in.rest();
    const Run whole = parse(bytes, {});
    const Run cut = parse(bytes, sizes);
    FUZZ_CHECK(whole.responses.size() == cut.responses.size());
    for (std::size_t i = 0; i < whole.responses.size(); ++i) {
        FUZZ_CHECK(whole.responses[i].is_data == cut.responses[i].is_data);
        FUZZ_CHECK(whole.responses[i].status == cut.responses[i].status);
        FUZZ_CHECK(whole.responses[i].data == cut.responses[i].data);
    }
    FUZZ_CHECK(whole.garbage == cut.garbage);
    // The rest is the unfinished response: at most a header, a length and 127 data bytes.
    FUZZ_CHECK(whole.garbage + whole.response_bytes <= bytes.size());
    FUZZ_CHECK(bytes.size() - whole.garbage - whole.response_bytes <= 2 + 127);
    return 0;
}
