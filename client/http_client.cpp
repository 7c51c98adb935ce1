#include "client/http_client.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <algorithm>
#include <cctype>

namespace demcal::client {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

std::string ServerUrl::to_string() const { return "http://" + host + ":" + port + base_path; }

std::optional<ServerUrl> parse_server_url(std::string_view url) {
    if (url.rfind("http://", 0) == 0) {
        url.remove_prefix(7);
    } else if (url.find("://") != std::string_view::npos) {
        return std::nullopt;
    }
    ServerUrl u;
    const auto slash = url.find('/');
    std::string_view hostport = url.substr(0, slash);
    if (slash != std::string_view::npos) {
        std::string_view path = url.substr(slash);
        while (!path.empty() && path.back() == '/') path.remove_suffix(1);
        u.base_path = std::string(path);
    }
    if (hostport.empty()) return std::nullopt;
    if (hostport.front() == '[') {  // [::1]:8080
        const auto close = hostport.find(']');
        if (close == std::string_view::npos) return std::nullopt;
        u.host = std::string(hostport.substr(1, close - 1));
        hostport.remove_prefix(close + 1);
        if (!hostport.empty()) {
            if (hostport.front() != ':') return std::nullopt;
            u.port = std::string(hostport.substr(1));
        }
    } else {
        const auto colon = hostport.rfind(':');
        u.host = std::string(hostport.substr(0, colon));
        if (colon != std::string_view::npos) u.port = std::string(hostport.substr(colon + 1));
    }
    if (u.host.empty() || u.port.empty() ||
        !std::all_of(u.port.begin(), u.port.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        return std::nullopt;
    return u;
}

std::string HttpResponse::header(const std::string& lower_name) const {
    auto it = headers.find(lower_name);
    return it == headers.end() ? std::string() : it->second;
}

HttpClient::HttpClient(ServerUrl url, std::string token, std::chrono::milliseconds timeout)
    : url_(std::move(url)), token_(std::move(token)), timeout_(timeout) {}

HttpResponse HttpClient::request(std::string_view method, std::string_view target, const std::string& body,
                                 std::string_view content_type) {
    net::io_context ioc;
    beast::tcp_stream stream(ioc);
    beast::error_code ec;
    net::ip::tcp::resolver resolver(ioc);
    auto endpoints = resolver.resolve(url_.host, url_.port, ec);
    if (ec) throw ConnectError("cannot resolve " + url_.host + ": " + ec.message());
    stream.expires_after(timeout_);
    stream.connect(endpoints, ec);
    if (ec) throw ConnectError("cannot connect to " + url_.to_string() + ": " + ec.message());

    http::request<http::string_body> req{http::string_to_verb(beast::string_view(method.data(), method.size())), url_.base_path + std::string(target), 11};
    req.set(http::field::host, url_.host + ":" + url_.port);
    req.set(http::field::user_agent, "demcal-cli");
    req.set(http::field::accept, "application/json, application/problem+json");
    if (!token_.empty()) req.set(http::field::authorization, "Bearer " + token_);
    if (!body.empty() || method == "POST") {
        req.set(http::field::content_type, beast::string_view(content_type.data(), content_type.size()));
        req.body() = body;
    }
    req.keep_alive(false);
    req.prepare_payload();
    http::write(stream, req, ec);
    if (ec) throw ConnectError("cannot send to " + url_.to_string() + ": " + ec.message());

    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::uint64_t{1} << 31);
    http::read(stream, buffer, parser, ec);
    if (ec) throw ConnectError("no answer from " + url_.to_string() + ": " + ec.message());
    const auto& res = parser.get();
    HttpResponse out;
    out.status = static_cast<int>(res.result_int());
    for (const auto& f : res) {
        std::string name(f.name_string());
        std::transform(name.begin(), name.end(), name.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        out.headers[name] = std::string(f.value());
    }
    out.body = res.body();
    stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ec);
    return out;
}

}  // namespace demcal::client
