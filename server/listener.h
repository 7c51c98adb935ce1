#pragma once
// Listener: accepts connections and starts a Session for each, on its own strand. Over
// max_connections a new connection is closed at once (existing clients are unaffected).

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>

#include <memory>

#include "server/session.h"

namespace demcal::server {

class Listener : public std::enable_shared_from_this<Listener> {
public:
    // Binds and listens; throws boost::system::system_error (e.g. address in use).
    Listener(boost::asio::io_context& ioc, const boost::asio::ip::tcp::endpoint& endpoint, HttpContext& ctx);
    void run();
    // Stops accepting (posted to the listener's strand). Safe from any thread.
    void stop();
    unsigned short port() const { return port_; }

private:
    void accept();
    void on_accept(boost::beast::error_code ec, boost::asio::ip::tcp::socket socket);

    boost::asio::io_context& ioc_;
    boost::asio::ip::tcp::acceptor acceptor_;
    HttpContext& ctx_;
    unsigned short port_ = 0;
};

}  // namespace demcal::server
