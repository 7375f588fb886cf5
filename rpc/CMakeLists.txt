# The transport: the services' generated gRPC code, channels and call contexts, blob streaming,
# and the one mapping between absl::Status and grpc::Status. Everything that speaks gRPC links
# this; the messages alone are stitchlab_proto.
get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
set(RPC_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(service_out ${RPC_GEN_DIR}/stitchlab/v1/service)
file(MAKE_DIRECTORY ${RPC_GEN_DIR})
add_custom_command(
  OUTPUT ${service_out}.grpc.pb.cc ${service_out}.grpc.pb.h
  COMMAND protobuf::protoc --proto_path=${PROJECT_SOURCE_DIR}/proto --grpc_out=${RPC_GEN_DIR}
          --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} stitchlab/v1/service.proto
  DEPENDS ${PROJECT_SOURCE_DIR}/proto/stitchlab/v1/service.proto protobuf::protoc
  COMMENT "grpc_cpp_plugin stitchlab/v1/service.proto")

add_library(stitchlab_rpc
  ${service_out}.grpc.pb.cc
  ${service_out}.grpc.pb.h
  blob_stream.cc
  grpc_status.cc
  rpc_client.cc
)
target_include_directories(stitchlab_rpc PUBLIC ${RPC_GEN_DIR})
target_link_libraries(stitchlab_rpc PUBLIC stitchlab_proto stitchlab_common gRPC::grpc++
  absl::status absl::statusor)
