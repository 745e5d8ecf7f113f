// Request line parsing. Syntax only (and the name); argument meaning is checked by the handler.
#include "ipc/request.hpp"

#include <algorithm>

namespace imud::ipc {
namespace {

constexpr std::size_t kMaxNameLength = 16;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

// Shown in messages: a bounded, printable excerpt so an error never echoes a huge or binary
// request back (the encoder escapes it, but a short quote is what a human wants anyway).
std::string excerpt(std::string_view s) {
    constexpr std::size_t kMax = 32;
    std::string out;
    for (char c : s.substr(0, kMax)) {
        const auto u = static_cast<unsigned char>(c);
        out += (u >= 0x20 && u < 0x7f) ? c : '?';
    }
    if (s.size() > kMax) out += "...";
    return out;
}

const char* json_type_name(const nlohmann::json& j) { return j.type_name(); }

}  // namespace

const std::vector<std::string_view>& request_names() {
    static const std::vector<std::string_view> names{
        "VERSION", "DEVICES", "WATCH",  "POLL",     "BIAS",      "GET",         "SET",
        "RESET",   "ADD",     "REMOVE", "SELFTEST", "CALIBRATE", "CALIBRATION", "CAPTURE"};
    return names;
}

bool is_privileged_request(std::string_view name) {
    return name == "SET" || name == "RESET" || name == "ADD" || name == "REMOVE" ||
           name == "SELFTEST" || name == "CALIBRATE" || name == "CALIBRATION" || name == "CAPTURE";
}

std::variant<Request, std::string> parse_request(std::string_view line, std::size_t max_bytes) {
    if (line.size() > max_bytes) {
        return "request too long (" + std::to_string(line.size()) + " bytes, at most " +
               std::to_string(max_bytes) + ")";
    }
    std::string_view s = trim(line);
    if (s.empty()) return std::string("empty request");
    if (s.front() != '?') {
        return "a request starts with '?', e.g. ?VERSION; (got \"" + excerpt(s) + "\")";
    }
    s.remove_prefix(1);
    if (!s.empty() && s.back() == ';') {
        s.remove_suffix(1);
        s = trim(s);
    }

    std::size_t n = 0;
    while (n < s.size() && s[n] != '=' && s[n] != ';' && !is_blank(s[n])) ++n;
    const std::string_view name = s.substr(0, n);
    if (name.empty()) return std::string("missing request name after '?'");
    const bool upper =
        std::all_of(name.begin(), name.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (!upper || name.size() > kMaxNameLength) {
        return "bad request name \"" + excerpt(name) +
               "\" (names are upper-case letters, e.g. ?WATCH)";
    }
    const auto& known = request_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string msg = "unknown request ?" + std::string(name) + " (known:";
        for (auto k : known) msg += " " + std::string(k);
        return msg + ")";
    }

    Request r{std::string(name), nlohmann::json::object()};
    std::string_view rest = s.substr(n);
    if (rest.empty()) return r;
    if (rest.front() != '=') {
        return "unexpected \"" + excerpt(rest) + "\" after ?" + r.name + " (expected '=' or ';')";
    }
    rest.remove_prefix(1);
    if (trim(rest).empty()) return "missing JSON object after ?" + r.name + "=";

    nlohmann::json args = nlohmann::json::parse(rest, nullptr, /*allow_exceptions=*/false);
    if (args.is_discarded()) {
        // Re-parse with exceptions only on the error path, for nlohmann's precise message.
        try {
            const auto ignored = nlohmann::json::parse(rest);
            (void)ignored;
        } catch (const nlohmann::json::exception& e) {
            // parse_error for bad syntax, out_of_range for a number such as 1e400.
            return "bad JSON after ?" + r.name + "=: " + e.what();
        }
        return "bad JSON after ?" + r.name + "=";
    }
    if (!args.is_object()) {
        return "the argument of ?" + r.name + " must be a JSON object, got " + json_type_name(args);
    }
    if ((r.name == "VERSION" || r.name == "DEVICES" || r.name == "POLL") && !args.empty()) {
        return "?" + r.name + " takes no arguments";
    }
    r.args = std::move(args);
    return r;
}

}  // namespace imud::ipc
