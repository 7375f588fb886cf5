# The Python client (package `stitchlab`, docs/python.md): its modules are copied and its gRPC
# stubs generated into ${CMAKE_BINARY_DIR}/python, so that `PYTHONPATH=build/python
# /usr/bin/python3` imports it. The stubs land inside the package (stitchlab/v1/*_pb2.py) because
# the generated code imports `stitchlab.v1`, which would otherwise collide with the package.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python)
set(PYTHON_SOURCES stitchlab/__init__.py stitchlab/client.py)

set(python_outputs)
foreach(source ${PYTHON_SOURCES})
  add_custom_command(
    OUTPUT ${PYTHON_PACKAGE_DIR}/${source}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source}
            ${PYTHON_PACKAGE_DIR}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  list(APPEND python_outputs ${PYTHON_PACKAGE_DIR}/${source})
endforeach()

set(proto_dir ${PROJECT_SOURCE_DIR}/proto)
set(proto_inputs)
set(stub_outputs ${PYTHON_PACKAGE_DIR}/stitchlab/v1/__init__.py)
foreach(proto config dataset job sweep service)
  list(APPEND proto_inputs ${proto_dir}/stitchlab/v1/${proto}.proto)
  list(APPEND stub_outputs ${PYTHON_PACKAGE_DIR}/stitchlab/v1/${proto}_pb2.py)
endforeach()
list(APPEND stub_outputs ${PYTHON_PACKAGE_DIR}/stitchlab/v1/service_pb2_grpc.py)
add_custom_command(
  OUTPUT ${stub_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PYTHON_PACKAGE_DIR}/stitchlab/v1
  COMMAND protobuf::protoc --proto_path=${proto_dir} --python_out=${PYTHON_PACKAGE_DIR}
          --grpc_python_out=${PYTHON_PACKAGE_DIR}
          --plugin=protoc-gen-grpc_python=${GRPC_PYTHON_PLUGIN} ${proto_inputs}
  COMMAND ${CMAKE_COMMAND} -E touch ${PYTHON_PACKAGE_DIR}/stitchlab/v1/__init__.py
  DEPENDS ${proto_inputs} protobuf::protoc
  COMMENT "Python stubs of stitchlab/v1")

add_custom_target(stitchlab_python ALL DEPENDS ${python_outputs} ${stub_outputs})
