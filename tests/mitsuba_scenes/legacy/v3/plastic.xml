<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/plastic.xml in Mitsuba 3 syntax, its sRGB colours decoded to linear RGB by hand (to six
     digits: the images agree to far better than 1 %, not to the bit). -->
<scene version="3.0.0">
	<integrator type="volpath">
		<integer name="max_depth" value="5"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="stratified">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="plastic">
			<rgb name="diffuse_reflectance" value="0.491021, 0.266356, 0.107023"/>
			<float name="int_ior" value="1.5"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughplastic">
			<string name="distribution" value="beckmann"/>
			<float name="alpha" value="0.15"/>
			<rgb name="diffuse_reflectance" value="0.033105, 0.132868, 0.603827"/>
			<rgb name="specular_reflectance" value="1, 1, 1"/>
			<boolean name="nonlinear" value="true"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.318547"/>
		</bsdf>
	</shape>

	<emitter type="point">
		<point name="position" x="-1" y="3" z="2"/>
		<rgb name="intensity" value="8, 8, 8"/>
	</emitter>
</scene>
