# The deployment files (compose, .dockerignore, Dockerfile, Kubernetes) checked as data: no Docker
# engine runs on the build machines.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docker.deployment_files
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docker_files.py ${VOXEL_SOURCE_DIR})
set_tests_properties(docker.deployment_files PROPERTIES LABELS docker)
