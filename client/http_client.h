#pragma once
// HttpClient: a small synchronous HTTP/1.1 client over Boost.Beast, one connection per request
// (the CLI makes a handful of calls; simplicity beats keep-alive here). Every call has a deadline.

#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace demcal::client {

// The server could not be reached (resolve, connect, timeout, connection reset). Exit code 3.
class ConnectError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ServerUrl {
    std::string host;
    std::string port = "80";
    std::string base_path;  // "" or "/prefix" (no trailing slash)
    std::string to_string() const;
};

// Accepts "http://host[:port][/prefix]" and "host:port". nullopt otherwise (https is not supported:
// terminate TLS in a reverse proxy).
std::optional<ServerUrl> parse_server_url(std::string_view url);

struct HttpResponse {
    int status = 0;
    std::map<std::string, std::string> headers;  // lower-case names
    std::string body;
    std::string header(const std::string& lower_name) const;
};

class HttpClient {
public:
    HttpClient(ServerUrl url, std::string token = {}, std::chrono::milliseconds timeout = std::chrono::seconds(30));

    // target is relative to the base path, e.g. "/jobs?limit=5". Throws ConnectError.
    HttpResponse request(std::string_view method, std::string_view target, const std::string& body = {},
                         std::string_view content_type = "application/json");
    HttpResponse get(std::string_view target) { return request("GET", target); }

    const ServerUrl& url() const { return url_; }

private:
    ServerUrl url_;
    std::string token_;
    std::chrono::milliseconds timeout_;
};

}  // namespace demcal::client
