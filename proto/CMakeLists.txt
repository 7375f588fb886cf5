# Generated messages and services, plus the validation of configs that both the client (sweep
# files) and the coordinator (every submitted spec) apply.
set(STITCHLAB_PROTOS
  stitchlab/v1/config.proto
  stitchlab/v1/dataset.proto
  stitchlab/v1/job.proto
  stitchlab/v1/sweep.proto
  stitchlab/v1/service.proto
)
get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)

set(PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PROTO_GEN_DIR})
set(PROTO_SRCS)
foreach(proto ${STITCHLAB_PROTOS})
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(dir ${proto} DIRECTORY)
  set(out ${PROTO_GEN_DIR}/${dir}/${stem})
  set(outputs ${out}.pb.cc ${out}.pb.h)
  set(plugin_args)
  if(stem STREQUAL "service")
    list(APPEND outputs ${out}.grpc.pb.cc ${out}.grpc.pb.h)
    set(plugin_args --grpc_out=${PROTO_GEN_DIR} --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
            --cpp_out=${PROTO_GEN_DIR} ${plugin_args} ${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto} protobuf::protoc
    COMMENT "protoc ${proto}")
  list(APPEND PROTO_SRCS ${outputs})
endforeach()

add_library(stitchlab_proto
  ${PROTO_SRCS}
  spec_validator.cc
  dataset_check.cc
  job_key.cc
  names.cc
  rpc_client.cc
  blob_stream.cc
)
target_include_directories(stitchlab_proto PUBLIC ${PROTO_GEN_DIR})
target_link_libraries(stitchlab_proto PUBLIC
  stitchlab_common protobuf::libprotobuf gRPC::grpc++ absl::status absl::statusor absl::strings)
