<?xml version="1.0" encoding="utf-8"?>
<!-- Participating media lit by an area light, for tests/media.rs: on the left a ball of fog
     behind an index-matched (null) boundary, chromatic, forward-scattering; on the right a
     glass ball of murky water (a dielectric boundary with a medium inside). The camera is in
     vacuum. Reference: render_media_references.py (Mitsuba 3.5.0, scalar_rgb, volpath). -->
<scene version="3.0.0">
	<integrator type="volpath">
		<integer name="max_depth" value="12"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1.3, 4.2" target="0, 0.6, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="64"/>
			<integer name="height" value="48"/>
			<rfilter type="box"/>
			<string name="pixel_format" value="rgb"/>
		</film>
	</sensor>

	<medium type="homogeneous" id="fog">
		<rgb name="sigma_t" value="0.375, 0.625, 1.0"/>
		<rgb name="albedo" value="0.95, 0.85, 0.7"/>
		<float name="scale" value="4"/>
		<phase type="hg">
			<float name="g" value="0.5"/>
		</phase>
	</medium>

	<shape type="sphere">
		<point name="center" x="-0.75" y="0.65" z="0"/>
		<float name="radius" value="0.6"/>
		<bsdf type="null"/>
		<ref name="interior" id="fog"/>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.75" y="0.55" z="0.2"/>
		<float name="radius" value="0.5"/>
		<bsdf type="dielectric">
			<float name="int_ior" value="1.33"/>
		</bsdf>
		<medium type="homogeneous" name="interior">
			<float name="sigma_t" value="2"/>
			<rgb name="albedo" value="0.6, 0.8, 0.9"/>
			<float name="scale" value="1.5"/>
		</medium>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.6, 0.6, 0.6"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<scale value="3"/>
			<translate x="0" y="0" z="-1.5"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.5, 0.3, 0.2"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.6" y="0.6"/>
			<rotate x="1" angle="90"/>
			<translate x="0" y="2.4" z="0.2"/>
		</transform>
		<!-- Black: the lamp reflects nothing (caustic and Mitsuba disagree by 0.9 % on the
		     light an emitter without a BSDF reflects, which has nothing to do with media). -->
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0, 0, 0"/>
		</bsdf>
		<emitter type="area">
			<rgb name="radiance" value="12, 12, 12"/>
		</emitter>
	</shape>
</scene>
