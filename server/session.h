#pragma once
// Session: one HTTP/1.1 connection (keep-alive, one request at a time).
//
// Each read has a deadline and a size limit: the header must arrive within header_timeout (a
// slowloris client sending a byte a second is cut off there; other connections never notice, as
// everything is asynchronous) and may be at most header_limit bytes (431); a Content-Length over
// max_body is refused with 413 before a byte of the body is read; a chunked body is cut at
// max_body (413); the body must arrive within body_timeout. The request is then handed to the
// handler pool (Router::handle may touch SQLite, which must not block the I/O threads) and the
// response is written back on the session's strand. Early refusals close the connection.

#include <boost/asio/thread_pool.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>

#include "server/http_types.h"
#include "server/router.h"

namespace demcal::server {

struct HttpLimits {
    std::size_t max_body = 256 * 1024;            // [bytes]
    std::uint32_t header_limit = 8 * 1024;        // [bytes]
    std::chrono::milliseconds header_timeout{10000};  // also the keep-alive idle timeout
    std::chrono::milliseconds body_timeout{30000};
    std::chrono::milliseconds write_timeout{30000};
    int max_connections = 512;
};

// State shared by the listener and every session. Outlives them all.
struct HttpContext {
    const Router& router;
    boost::asio::thread_pool& handlers;
    HttpLimits limits;
    std::atomic<bool> draining{false};
    std::atomic<int> connections{0};
    std::atomic<int> in_flight{0};  // requests read but not yet answered
};

class Session : public std::enable_shared_from_this<Session> {
public:
    Session(boost::asio::ip::tcp::socket&& socket, HttpContext& ctx);
    ~Session();
    void run();

private:
    void read_header();
    void on_header(boost::beast::error_code ec, std::size_t bytes);
    void read_body();
    void on_body(boost::beast::error_code ec, std::size_t bytes);
    void refuse(http::status status, const char* type, const char* title, std::string detail);
    void write(std::shared_ptr<Response> res, bool counted);
    void on_write(bool close, bool counted, boost::beast::error_code ec, std::size_t bytes);
    void close();

    boost::beast::tcp_stream stream_;
    boost::beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::string_body>> parser_;
    std::shared_ptr<Response> res_;
    std::shared_ptr<http::response<http::empty_body>> continue_;
    HttpContext& ctx_;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace demcal::server
