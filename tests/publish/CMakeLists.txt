# Publishers of trackd: JSON encoding, stdout, socket, MQTT (real mosquitto), pcapng (tshark).
trk_add_host_test(test_publish_json SOURCES test_publish_json.c LIBS trkd_publish m)
trk_add_host_test(test_publish_sock SOURCES test_publish_sock.c LIBS trkd_publish)
trk_add_host_test(test_publish_mqtt SOURCES test_publish_mqtt.c LIBS trkd_publish)
