# Writes a .cpp defining demcal::server::openapi_document() with the text of IN.
# Usage: cmake -DIN=openapi.yaml -DOUT=openapi_doc.cpp -P embed_openapi.cmake
file(READ "${IN}" content)
file(WRITE "${OUT}.tmp"
  "// Generated from openapi.yaml by server/embed_openapi.cmake. Do not edit.\n"
  "#include \"server/openapi_doc.h\"\n"
  "namespace demcal::server {\n"
  "std::string_view openapi_document() {\n"
  "    static constexpr const char text[] = R\"demcal_openapi(${content})demcal_openapi\";\n"
  "    return {text, sizeof text - 1};\n"
  "}\n"
  "}  // namespace demcal::server\n")
file(RENAME "${OUT}.tmp" "${OUT}")
