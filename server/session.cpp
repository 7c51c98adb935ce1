#include "server/session.h"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <spdlog/spdlog.h>

#include "server/problem.h"

namespace demcal::server {

namespace beast = boost::beast;
namespace net = boost::asio;

Session::Session(net::ip::tcp::socket&& socket, HttpContext& ctx) : stream_(std::move(socket)), ctx_(ctx) {
    ++ctx_.connections;
}

Session::~Session() { --ctx_.connections; }

void Session::run() {
    net::dispatch(stream_.get_executor(), beast::bind_front_handler(&Session::read_header, shared_from_this()));
}

void Session::read_header() {
    parser_.emplace();
    parser_->header_limit(ctx_.limits.header_limit);
    parser_->body_limit(ctx_.limits.max_body);
    stream_.expires_after(ctx_.limits.header_timeout);
    http::async_read_header(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&Session::on_header, shared_from_this()));
}

void Session::refuse(http::status status, const char* type, const char* title, std::string detail) {
    Problem p;
    p.status = status;
    p.type = problem_type::demcal(type);
    p.title = title;
    p.detail = std::move(detail);
    auto res = std::make_shared<Response>(make_problem_response(p, 11, false));
    spdlog::info("{} {}", static_cast<int>(status), p.detail);
    write(std::move(res), false);
}

void Session::on_header(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == net::error::connection_reset || ec == net::error::operation_aborted)
        return close();
    if (ec == beast::error::timeout) {
        if (buffer_.size() > 0) spdlog::info("closing a connection: request header not received in time");
        return close();
    }
    if (ec == http::error::header_limit)
        return refuse(http::status::request_header_fields_too_large, "header-too-large", "Request header too large",
                      "the request header exceeds " + std::to_string(ctx_.limits.header_limit) + " bytes");
    if (ec == http::error::body_limit)  // Content-Length over the limit is detected with the header
        return refuse(http::status::payload_too_large, "too-large", "Request body too large",
                      "the body exceeds " + std::to_string(ctx_.limits.max_body) + " bytes");
    if (ec) return refuse(http::status::bad_request, "bad-request", "Bad request", "malformed HTTP request");

    started_ = std::chrono::steady_clock::now();
    if (ctx_.draining.load())
        return refuse(http::status::service_unavailable, "shutting-down", "Shutting down",
                      "the server is shutting down; retry later");
    const auto& req = parser_->get();
    if (auto len = parser_->content_length(); len && *len > ctx_.limits.max_body)
        return refuse(http::status::payload_too_large, "too-large", "Request body too large",
                      "Content-Length " + std::to_string(*len) + " exceeds " + std::to_string(ctx_.limits.max_body) +
                          " bytes");
    if (beast::iequals(req[http::field::expect], "100-continue") && !parser_->is_done()) {
        continue_ = std::make_shared<http::response<http::empty_body>>(http::status::continue_, req.version());
        stream_.expires_after(ctx_.limits.write_timeout);
        http::async_write(stream_, *continue_, [self = shared_from_this()](beast::error_code wec, std::size_t) {
            self->continue_.reset();
            if (wec) return self->close();
            self->read_body();
        });
        return;
    }
    read_body();
}

void Session::read_body() {
    stream_.expires_after(ctx_.limits.body_timeout);
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&Session::on_body, shared_from_this()));
}

void Session::on_body(beast::error_code ec, std::size_t) {
    if (ec == http::error::body_limit)
        return refuse(http::status::payload_too_large, "too-large", "Request body too large",
                      "the body exceeds " + std::to_string(ctx_.limits.max_body) + " bytes");
    if (ec == beast::error::timeout) {
        spdlog::info("closing a connection: request body not received in time");
        return close();
    }
    if (ec) return close();

    // Off the I/O thread: the router may wait on SQLite.
    ++ctx_.in_flight;
    auto req = std::make_shared<Request>(parser_->release());
    net::post(ctx_.handlers, [self = shared_from_this(), req] {
        auto res = std::make_shared<Response>(self->ctx_.router.handle(*req));
        if (self->ctx_.draining.load()) res->keep_alive(false);
        spdlog::info("{} {} {} {:.1f}ms", std::string(req->method_string()), std::string(req->target()),
                     res->result_int(),
                     std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - self->started_).count());
        net::post(self->stream_.get_executor(), [self, res] { self->write(res, true); });
    });
}

void Session::write(std::shared_ptr<Response> res, bool counted) {
    res_ = std::move(res);
    const bool close_after = !res_->keep_alive();
    stream_.expires_after(ctx_.limits.write_timeout);
    http::async_write(stream_, *res_,
                      beast::bind_front_handler(&Session::on_write, shared_from_this(), close_after, counted));
}

void Session::on_write(bool close_after, bool counted, beast::error_code ec, std::size_t) {
    if (counted) --ctx_.in_flight;
    res_.reset();
    if (ec || close_after) return close();
    read_header();
}

void Session::close() {
    beast::error_code ec;
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    stream_.socket().close(ec);
}

}  // namespace demcal::server
