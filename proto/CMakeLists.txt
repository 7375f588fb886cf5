# The messages of stitchlab/v1 (generated, no gRPC) and what every user of them shares: the
# validation of configs (the client on sweep files, the coordinator on every submitted spec),
# job keys and enum names. The services' gRPC code is in rpc/.
set(STITCHLAB_PROTOS
  stitchlab/v1/config.proto
  stitchlab/v1/dataset.proto
  stitchlab/v1/job.proto
  stitchlab/v1/sweep.proto
  stitchlab/v1/service.proto
)
set(PROTO_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${PROTO_GEN_DIR})
set(PROTO_SRCS)
foreach(proto ${STITCHLAB_PROTOS})
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(dir ${proto} DIRECTORY)
  set(out ${PROTO_GEN_DIR}/${dir}/${stem})
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
            --cpp_out=${PROTO_GEN_DIR} ${proto}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${proto} protobuf::protoc
    COMMENT "protoc ${proto}")
  list(APPEND PROTO_SRCS ${out}.pb.cc ${out}.pb.h)
endforeach()

add_library(stitchlab_proto
  ${PROTO_SRCS}
  spec_validator.cc
  dataset_check.cc
  job_key.cc
  names.cc
  unknown_fields.cc
)
target_include_directories(stitchlab_proto PUBLIC ${PROTO_GEN_DIR})
target_link_libraries(stitchlab_proto PUBLIC stitchlab_common protobuf::libprotobuf absl::status
  absl::statusor absl::strings)
