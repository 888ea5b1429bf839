<scene version="3.0.0">
  <default name="spp" value="4"/>
  <default name="r" value="0.5"/>
  <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 1, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/>
      <rfilter type="box"/></film>
  </sensor>
  <bsdf type="dielectric" id="glass"><string name="int_ior" value="bk7"/></bsdf>
  <bsdf type="twosided" id="floor"><bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf></bsdf>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="1, 3, 0" target="0, 0, 0"/></transform>
    <float name="cutoff_angle" value="30"/></emitter>
  <shape type="sphere"><float name="radius" value="$r"/><ref id="glass"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/></transform><ref id="floor"/></shape>
  <shape type="cube"><transform name="to_world"><translate x="1.5"/><scale x="0.3" y="0.3" z="0.3"/></transform>
    <bsdf type="conductor"/></shape>
  <shape type="cylinder"><float name="radius" value="0.2"/><ref id="glass"/></shape>
  <shape type="disk"><emitter type="area"><rgb name="radiance" value="2"/></emitter>
    <transform name="to_world"><translate y="2.5"/><rotate x="1" angle="90"/></transform></shape>
</scene>
