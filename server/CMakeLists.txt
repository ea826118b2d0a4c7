# cpp-httplib service: request parsing, limits, caching, metrics, the web viewer.

# The viewer page is compiled in; re-generated whenever server/web/index.html changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html VIEWER_HTML)
configure_file(src/viewer_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp @ONLY)
# GET /docs: its page and the vendored Redoc bundle, compiled in the same way.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/docs.html
             ${CMAKE_CURRENT_SOURCE_DIR}/web/redoc/redoc.standalone.js)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/docs.html DOCS_HTML)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/redoc/redoc.standalone.js REDOC_JS)
# The bundle's one outside resource (a logo in the sidebar) becomes an empty inline SVG: no request
# leaves the server and the page's Content-Security-Policy holds.
string(REPLACE "https://cdn.redoc.ly/redoc/logo-mini.svg" "data:image/svg+xml,%3Csvg xmlns=%27http://www.w3.org/2000/svg%27/%3E"
       REDOC_JS "${REDOC_JS}")
configure_file(src/docs_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/docs_page.cpp @ONLY)
# GET /web/maplibre-gl.js and .css: the vendored MapLibre GL JS for web maps of the tiles.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/maplibre/maplibre-gl.js
             ${CMAKE_CURRENT_SOURCE_DIR}/web/maplibre/maplibre-gl.css)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/maplibre/maplibre-gl.js MAPLIBRE_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/maplibre/maplibre-gl.css MAPLIBRE_CSS)
configure_file(src/maplibre_bundle.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/maplibre_bundle.cpp @ONLY)

add_library(voxel_server
  src/server.cpp
  src/http_front.cpp
  src/chunked_body.cpp
  src/descriptor_budget.cpp
  src/memory_budget.cpp
  src/listen_urls.cpp
  src/context.cpp
  src/idle_trim.cpp
  src/router.cpp
  src/query.cpp
  src/render_request.cpp
  src/overlay_request.cpp
  src/camera_resolve.cpp
  src/catalog.cpp
  src/etag.cpp
  src/render_gate.cpp
  src/client_watch.cpp
  src/metrics.cpp
  src/access_log.cpp
  src/routes_render.cpp
  src/routes_datasets.cpp
  src/routes_ops.cpp
  src/routes_flyover.cpp
  src/openapi.cpp
  src/viewer.cpp
  src/static_content.cpp
  src/cors.cpp
  src/routes_dataset_views.cpp
  src/dataset_bounds.cpp
  src/web_mercator.cpp
  src/tile_warp.cpp
  src/routes_tiles.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_page.cpp
  src/docs.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/docs_page.cpp
  src/maplibre.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/maplibre_bundle.cpp
)
target_include_directories(voxel_server PUBLIC include PRIVATE src)
# zlib: the static files' gzip, made once (src/static_content.cpp).
pkg_check_modules(ZLIB_PC REQUIRED IMPORTED_TARGET zlib)
target_link_libraries(voxel_server
  PUBLIC voxel_renderer voxel_overlay voxel_config voxel_codec
  PRIVATE voxel_ingest voxel_flyover PkgConfig::HTTPLIB PkgConfig::ZLIB_PC Threads::Threads)
voxel_package_library(voxel_server server)  # static + shared, exported as voxel::server (cmake/VoxelPackage.cmake)
