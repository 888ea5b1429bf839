<scene version="3.0.0">
    <!-- The camera shared by the box scenes; $spp and $res come from the including scene or
         from the command line (-D spp=... -D res=...). -->
    <sensor type="perspective" id="camera">
        <string name="fov_axis" value="smaller"/>
        <float name="fov" value="39.3"/>
        <float name="near_clip" value="0.1"/>
        <transform name="to_world">
            <lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="tent"/>
            <string name="pixel_format" value="rgb"/>
        </film>
    </sensor>
</scene>
