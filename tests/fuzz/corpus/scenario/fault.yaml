model: ../ahc_scene.xml
fault: {kind: pump_trip, time: 3}
mru: {delay: 0.5}
