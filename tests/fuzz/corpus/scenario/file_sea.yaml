model: ../ahc_scene.xml
duration: 2
sea: {kind: file, file: x.csv}
