# The studio's server. websocketpp 0.8.2 (Debian) does not compile as C++20, so the part that
# includes it is a small library of its own compiled as C++17 with standalone asio; its header
# shows none of its types.
add_library(olp_web_server STATIC web_server.cpp)
add_library(olp::web_server ALIAS olp_web_server)
set_target_properties(olp_web_server PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_definitions(olp_web_server PRIVATE ASIO_STANDALONE)
target_include_directories(olp_web_server PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(olp_web_server SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(olp_web_server PRIVATE olp_warnings PUBLIC Threads::Threads)

# The JSON API over the Studio, and the page compiled in.
set(_page ${CMAKE_CURRENT_SOURCE_DIR}/page.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_page})
file(READ ${_page} OLP_STUDIO_PAGE)
configure_file(page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page.cpp @ONLY)
add_library(olp_studio_api STATIC api.cpp ${CMAKE_CURRENT_BINARY_DIR}/page.cpp)
target_include_directories(olp_studio_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(olp_studio_api PUBLIC olp::studio olp::scene olp::viewer olp::web_server olp_cli_common
                      PRIVATE olp_warnings)
