# tests/openapi: the OpenAPI generator (server/openapi.c) in a tiny program of its own, so its
# document can be validated whether or not steerlabd serves it yet.
add_executable(steerlab_openapi_dump openapi_dump.c ${PROJECT_SOURCE_DIR}/server/openapi.c)
target_include_directories(steerlab_openapi_dump PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(steerlab_openapi_dump PRIVATE steerlab)
