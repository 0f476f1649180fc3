# Device drivers: each turns one sensor's wire protocol into plain domain types.
add_subdirectory(rplidar)
