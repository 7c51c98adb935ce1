#pragma once
// The HTTP message types the router and the sessions exchange.

#include <boost/beast/http.hpp>

namespace demcal::server {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

}  // namespace demcal::server
